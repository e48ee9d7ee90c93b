/* The plain-C ABI between ipbench and a controller plugin (a shared library). Compiles as C11 and as C++.
 *
 * Only the types below cross the boundary: fixed-width integers, doubles, pointers to them, NUL-terminated strings
 * and function pointers. No C++ type and no exception ever does, so a plugin built with another compiler, standard
 * library, optimization level or sanitizer setting loads into any ipbench of the same ABI major.
 *
 * A plugin exports one symbol, whose name does not change with the ABI:
 *     const ipbench_plugin* ipbench_plugin_entry(void);
 * The table it returns starts with struct_size, abi_major, abi_minor, the only fields every ABI major keeps:
 * ipbench reads them first and refuses another major. Within a major, versions differ only by fields appended at
 * the end of a struct; every struct that can grow carries struct_size, and each side reads a field only when the
 * other side's struct_size covers it (IPBENCH_PLUGIN_HAS_FIELD).
 *
 * Status codes: every function that can fail returns an ipbench_status. Messages stay with their producer: the
 * host keeps the message of its last failed config callback (ipbench_host_config::error_message), the plugin
 * writes configure's message into the caller's buffer and keeps the message of a compute/reset/report exception
 * (ipbench_plugin::last_error). Strings handed out are valid until the next call on the same object. */
#ifndef IPBENCH_PLUGIN_H
#define IPBENCH_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#define IPBENCH_PLUGIN_ABI_MAJOR 2
#define IPBENCH_PLUGIN_ABI_MINOR 2
/* What each minor added (a field read only when the other side's struct_size covers it):
 *   2.1: ipbench_plugin::capabilities (IPBENCH_CAPABILITY_*); ipbench_controller_context::num_states, state_names,
 *        A_n, B_n, output_matrix_n (a design model of any size).
 *   2.2: ipbench_controller_context::input_delay_s, input_delay_max_s, computation_delay, measurement_delay_s,
 *        resolution (what sits between controller and plant, docs/plants.md); the design report's
 *        compensates_delays key. */
/** The entry symbol of ABI 2 and later (read its table's abi_major to tell which). */
#define IPBENCH_PLUGIN_ENTRY_SYMBOL "ipbench_plugin_entry"
/** The entry symbol of the retired C++ ABI 1 (a C++ Controller* crossed the boundary); ipbench refuses it. */
#define IPBENCH_PLUGIN_ENTRY_SYMBOL_ABI1 "ipbench_plugin_entry_v1"

/** Whether a struct of the given struct_size holds `field` (a field appended in a later minor version). */
#define IPBENCH_PLUGIN_HAS_FIELD(ptr, type, field) \
  ((ptr)->struct_size >= offsetof(type, field) + sizeof(((const type*)0)->field))

#if defined(_WIN32)
#define IPBENCH_PLUGIN_EXPORT __declspec(dllexport)
#else
#define IPBENCH_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Result of a call across the boundary. A fixed-width integer, not an enum, so its size is the same in C and C++. */
typedef int32_t ipbench_status;
enum {
  IPBENCH_STATUS_OK = 0,
  IPBENCH_STATUS_FAILED = 1,         /**< compute: the controller cannot go on (the run fails: controller_failed) */
  IPBENCH_STATUS_EXCEPTION = 2,      /**< an error with a message (ipbench_plugin::last_error) */
  IPBENCH_STATUS_OUT_OF_MEMORY = 3,  /**< an allocation failed */
  IPBENCH_STATUS_CONFIG_ERROR = 4,   /**< configure / host callbacks: bad YAML (exit 2, the message names FILE:LINE: KEY) */
  IPBENCH_STATUS_DESIGN_ERROR = 5    /**< configure: valid parameters but the design failed (exit 2, "design failed") */
};

/** Numeric range of a config read, like ipbench::Range: inclusive [min, max] (min exclusive if min_exclusive);
 *  NaN is never accepted, +-infinity only where the range reaches it and allow_infinite is non-zero. */
typedef struct ipbench_range {
  double min;  /**< -INFINITY for no lower bound */
  double max;  /**< INFINITY for no upper bound */
  int32_t min_exclusive;
  int32_t allow_infinite;
} ipbench_range;

/** One YAML mapping of the scenario (a controller's block or a child block), owned by the host; valid until the
 *  configure call it was handed to returns. */
typedef struct ipbench_config_block ipbench_config_block;

/** The host's typed, validated reads of a config block: the same checks, defaults and FILE:LINE: KEY messages as the
 *  built-in controllers get, and every value read is echoed into the run's resolved_scenario.yaml. Each function
 *  returns IPBENCH_STATUS_OK, IPBENCH_STATUS_CONFIG_ERROR (message: error_message) or IPBENCH_STATUS_OUT_OF_MEMORY.
 *  Optional arguments are pointers: NULL fallback = the key is required; NULL range = any number. */
typedef struct ipbench_host_config {
  uint32_t struct_size;
  uint32_t abi_major;
  uint32_t abi_minor;
  /** *present = 1 if the key is in the user's YAML or the defaults, else 0. */
  ipbench_status (*has)(ipbench_config_block* block, const char* key, int32_t* present);
  /** *present = 1 if the key is in the user's YAML (or set with --set), else 0. */
  ipbench_status (*user_has)(ipbench_config_block* block, const char* key, int32_t* present);
  ipbench_status (*get_double)(ipbench_config_block* block, const char* key, const double* fallback,
                               const ipbench_range* range, double* value);
  ipbench_status (*get_int)(ipbench_config_block* block, const char* key, const int32_t* fallback,
                            const ipbench_range* range, int32_t* value);
  /** *value = 1 or 0 (YAML true/false/yes/no). */
  ipbench_status (*get_bool)(ipbench_config_block* block, const char* key, const int32_t* fallback, int32_t* value);
  /** allowed: num_allowed accepted spellings (none: any string). *value is the host's copy, valid until the next
   *  call on this block. */
  ipbench_status (*get_string)(ipbench_config_block* block, const char* key, const char* fallback,
                               const char* const* allowed, size_t num_allowed, const char** value);
  /** A rows x cols matrix (nested lists, a flat list for a vector, a number for 1x1, {diag: [...]} for square),
   *  written row-major into values[rows * cols]; fallback (row-major, same shape) or NULL. */
  ipbench_status (*get_matrix)(ipbench_config_block* block, const char* key, int32_t rows, int32_t cols,
                               const double* fallback, double* values);
  /** The sub-mapping under key (absent = empty), owned by the host like its parent. */
  ipbench_status (*child)(ipbench_config_block* block, const char* key, ipbench_config_block** child);
  /** Fails on the first key of the user's mapping that nothing read ("unknown key; expected one of: ..."). */
  ipbench_status (*finish)(ipbench_config_block* block);
  /** Always returns IPBENCH_STATUS_CONFIG_ERROR, with the message "FILE:LINE: PATH.KEY: expected WHAT, got VALUE". */
  ipbench_status (*fail)(ipbench_config_block* block, const char* key, const char* expected);
  /** "FILE:LINE: PATH.KEY" of a key, for a plugin's own messages; *where valid until the next call on this block. */
  ipbench_status (*where)(ipbench_config_block* block, const char* key, const char** where);
  /** The message of the last failed call on any block of this configure call ("" if none). */
  const char* (*error_message)(const ipbench_config_block* block);
} ipbench_host_config;

/** What the host hands configure(): the design model and the loop's timing, sensors and actuator. It and every
 *  array and string it points at are valid during that configure() call only: copy what you keep. */
typedef struct ipbench_controller_context {
  uint32_t struct_size;
  double A[16];                     /**< continuous design model x' = A x + B u, 4x4 row-major; state x, x_dot, theta, theta_dot */
  double B[4];                      /**< 4x1, force on the cart [N] */
  const char* design_model;         /**< "analytic" or "mujoco": where A and B came from */
  int32_t num_outputs;              /**< q, the number of measured outputs */
  const char* const* output_names;  /**< q names, the order of ipbench_step_input::y ("x", "theta", ...) */
  const double* output_matrix;      /**< q x 4 row-major: y = output_matrix * state (+ noise) */
  const double* noise_std;          /**< q absolute standard deviations of the sensor noise */
  double control_period_s;          /**< compute() is called every period, u held in between */
  double u_max_N;                   /**< actuator saturation, INFINITY = none */
  const char* preset;               /**< plant preset ("paper", "ctms") or "" for a custom model */
  double reference_preview_s;       /**< scenario control.reference_preview_s (0 = no preview) */
  int32_t x_ref_preview_samples;    /**< length of ipbench_step_input::x_ref_preview_m (0 = none) */
  /* ABI 2.1: the design model of any size. A, B and output_matrix above are filled only for a 4-state model (the
   * cart-pole of today's plants, the only one a 2.0 plugin is configured with); these always are. */
  int32_t num_states;               /**< n, the length of the state (4: x, x_dot, theta, theta_dot) */
  const char* const* state_names;   /**< n names, the order of the state and of ipbench_step_input::true_state */
  const double* A_n;                /**< n x n row-major: x' = A x + B u */
  const double* B_n;                /**< n x 1 */
  const double* output_matrix_n;    /**< q x n row-major: y = output_matrix_n * state (+ noise) */
  /* ABI 2.2: what sits between controller and plant (docs/plants.md), whole numbers of physics steps [s]. The u
   * computed at t_k reaches the plant after a delay in [input_delay_s, input_delay_max_s] (equal: no jitter), one
   * control period more when computation_delay is non-zero; y_i at t is the state of t - measurement_delay_s[i]
   * (+ noise), rounded to a whole multiple of resolution[i] (0: not quantized). */
  double input_delay_s;             /**< transport delay of u, the shortest [s] */
  double input_delay_max_s;         /**< the longest (jitter); = input_delay_s without jitter [s] */
  int32_t computation_delay;        /**< 1: u from y at t_k is applied at t_k + control_period_s, 0: at t_k */
  const double* measurement_delay_s;/**< q measurement delays, output_names order [s] */
  const double* resolution;         /**< q quantization steps in the outputs' units (0 = none) */
} ipbench_controller_context;

/** One compute() call. Preallocated by the host; valid during the call only. */
typedef struct ipbench_step_input {
  uint32_t struct_size;
  double t_s;
  const double* y;                /**< num_outputs measured outputs (noisy), output_names order */
  int32_t num_outputs;
  double x_ref_m;                 /**< cart position reference [m] */
  const double* true_state;       /**< the plant's state (state_names order), only for plugins that declare
                                       IPBENCH_CAPABILITY_READS_TRUE_STATE; NULL otherwise (in an isolated worker a
                                       guard page: reading it fails the run with a message naming the true state) */
  const double* x_ref_preview_m;  /**< r(t + k period) for k < x_ref_preview_samples, or NULL without preview */
} ipbench_step_input;

/** A named per-run counter (e.g. QP iterations), written to metrics.json as controller_statistics. */
typedef struct ipbench_statistic {
  const char* name;  /**< owned by the plugin; valid until the next call on the instance */
  double value;
} ipbench_statistic;

/** Bits of ipbench_plugin::capabilities: what a plugin declares up front (ABI 2.1). */
enum {
  /** compute() reads ipbench_step_input::true_state (ideal full-state feedback): only such plugins get it. */
  IPBENCH_CAPABILITY_READS_TRUE_STATE = 1u << 0
};

/** The table a plugin's entry point returns; static, valid while the library is loaded. */
typedef struct ipbench_plugin {
  uint32_t struct_size;  /**< sizeof(ipbench_plugin) the plugin was built with */
  uint32_t abi_major;    /**< IPBENCH_PLUGIN_ABI_MAJOR the plugin was built with: ipbench refuses another */
  uint32_t abi_minor;    /**< IPBENCH_PLUGIN_ABI_MINOR the plugin was built with */
  const char* name;         /**< controller name in the registry, e.g. "my_pd" */
  const char* description;  /**< one line */
  const char* default_yaml; /**< defaults of its YAML block (the one place they live); may hold a by_preset: section */

  /** A new, unconfigured instance, or NULL when out of memory. */
  void* (*create)(void);
  /** Frees an instance from create() (NULL is a no-op). */
  void (*destroy)(void* instance);
  /** Reads the parameters and designs the controller. block_yaml: the block as YAML text (user keys over the
   *  defaults), for plugins that parse it themselves; config + block: the host's validated reads, which should be
   *  preferred (they echo what was read and give ipbench's messages). Returns OK, CONFIG_ERROR, DESIGN_ERROR or
   *  OUT_OF_MEMORY, with a one-line message in error[error_size] (empty on CONFIG_ERROR: the host's last callback
   *  error is used). */
  ipbench_status (*configure)(void* instance, const char* block_yaml, const ipbench_host_config* config,
                              ipbench_config_block* block, const ipbench_controller_context* context, char* error,
                              size_t error_size);
  /** Clears internal state for a new run (estimator, integrators). OK, EXCEPTION or OUT_OF_MEMORY. */
  ipbench_status (*reset)(void* instance);
  /** Writes the cart force [N] for this control period to *u_N (the host saturates it). Must not allocate.
   *  OK, FAILED (run ends: controller_failed), EXCEPTION (controller_exception) or OUT_OF_MEMORY. */
  ipbench_status (*compute)(void* instance, const ipbench_step_input* input, double* u_N);
  /** The configured design as YAML text (docs/plugins.md "Design report"), snprintf-style: writes at most
   *  buffer_size bytes including a NUL and sets *length to the full length without the NUL; the host calls again
   *  with a larger buffer when *length >= buffer_size. OK, EXCEPTION or OUT_OF_MEMORY. */
  ipbench_status (*design_report)(void* instance, char* buffer, size_t buffer_size, size_t* length);
  /** Optional (NULL: none). Counters since the last reset(): writes min(capacity, count) entries to out and sets
   *  *count to how many there are; the host calls again with capacity >= *count. OK, EXCEPTION or OUT_OF_MEMORY. */
  ipbench_status (*run_statistics)(void* instance, ipbench_statistic* out, size_t capacity, size_t* count);
  /** The message of the instance's last EXCEPTION status; never NULL. */
  const char* (*last_error)(void* instance);
  /* ABI 2.1 */
  /** IPBENCH_CAPABILITY_* bits (0: none; a 2.0 table without the field has none). */
  uint32_t capabilities;
} ipbench_plugin;

/** The type of the entry point. */
typedef const ipbench_plugin* (*ipbench_plugin_entry_fn)(void);

/** The entry point a plugin defines (IPBENCH_DEFINE_PLUGIN does, in C++): its table, never NULL. */
IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void);

#ifdef __cplusplus
}
#endif

#endif /* IPBENCH_PLUGIN_H */
