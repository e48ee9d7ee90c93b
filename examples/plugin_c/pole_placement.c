/* Example plugin in plain C11 over the C plugin ABI: the same law as examples/plugin_controller (state feedback by
 * pole placement, Ackermann's formula on the design model, with filtered derivatives of the measured x and theta
 * standing in for the velocities), written independently with hand-rolled 4x4 arithmetic. Registers as
 * "pole_placement_c". Needs only <api/ipbench_plugin.h> and the C library. */
#include <api/ipbench_plugin.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char kDefaults[] =
    "poles: [-2.0, -3.0, -4.0, -5.0]   # desired closed-loop poles [1/s] (real)\n"
    "derivative_filter_s: 0.02         # time constant of the first-order derivative filter [s]\n";

typedef struct pole_placement {
  double K[4];        /* u = -K (x - x_ref, x_dot, theta, theta_dot) */
  double tau_s;       /* derivative filter time constant */
  double dt_s;        /* control period */
  double x_prev_m, theta_prev_rad, x_dot_mps, theta_dot_radps;
  int x_index, theta_index;  /* positions of x and theta in the measured outputs */
  int first;                 /* no previous sample yet: the derivatives stay 0 */
  char error[256];           /* last_error(): this plugin never raises EXCEPTION, kept for the contract */
} pole_placement;

static void* create(void) {
  pole_placement* self = calloc(1, sizeof *self);
  if (self) self->first = 1;
  return self;
}

static void destroy(void* instance) { free(instance); }

/* c = a * b for row-major 4x4 matrices. */
static void mat4_mul(const double a[16], const double b[16], double c[16]) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += a[i * 4 + k] * b[k * 4 + j];
      c[i * 4 + j] = s;
    }
}

/* Solves M w = e4 (M row-major 4x4) by Gaussian elimination with partial pivoting; 0 if M is singular. */
static int solve_e4(double m[16], double w[4]) {
  double rhs[4] = {0.0, 0.0, 0.0, 1.0};
  for (int col = 0; col < 4; ++col) {
    int pivot = col;
    for (int r = col + 1; r < 4; ++r)
      if (fabs(m[r * 4 + col]) > fabs(m[pivot * 4 + col])) pivot = r;
    if (m[pivot * 4 + col] == 0.0) return 0;
    if (pivot != col) {
      for (int k = 0; k < 4; ++k) {
        const double t = m[col * 4 + k];
        m[col * 4 + k] = m[pivot * 4 + k];
        m[pivot * 4 + k] = t;
      }
      const double t = rhs[col];
      rhs[col] = rhs[pivot];
      rhs[pivot] = t;
    }
    for (int r = col + 1; r < 4; ++r) {
      const double f = m[r * 4 + col] / m[col * 4 + col];
      for (int k = col; k < 4; ++k) m[r * 4 + k] -= f * m[col * 4 + k];
      rhs[r] -= f * rhs[col];
    }
  }
  for (int r = 3; r >= 0; --r) {
    double s = rhs[r];
    for (int k = r + 1; k < 4; ++k) s -= m[r * 4 + k] * w[k];
    w[r] = s / m[r * 4 + r];
  }
  return 1;
}

/* Ackermann: K = e4' ctrb^-1 p(A), ctrb = [B, AB, A^2 B, A^3 B], p(s) = prod (s - pole_i).
 * e4' ctrb^-1 is the w solving ctrb' w = e4. Returns 0 when (A, B) is not controllable. */
static int ackermann(const double A[16], const double B[4], const double poles[4], double K[4]) {
  double columns[4][4]; /* columns[k] = A^k B */
  memcpy(columns[0], B, sizeof columns[0]);
  for (int k = 1; k < 4; ++k)
    for (int i = 0; i < 4; ++i) {
      double s = 0.0;
      for (int j = 0; j < 4; ++j) s += A[i * 4 + j] * columns[k - 1][j];
      columns[k][i] = s;
    }
  double ctrb_t[16]; /* row k of ctrb' is column k of ctrb */
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 4; ++i) ctrb_t[k * 4 + i] = columns[k][i];
  double w[4];
  if (!solve_e4(ctrb_t, w)) return 0;
  double pA[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  for (int p = 0; p < 4; ++p) {
    double factor[16], next[16];
    memcpy(factor, A, sizeof factor);
    for (int i = 0; i < 4; ++i) factor[i * 4 + i] -= poles[p];
    mat4_mul(pA, factor, next);
    memcpy(pA, next, sizeof pA);
  }
  for (int j = 0; j < 4; ++j) {
    double s = 0.0;
    for (int i = 0; i < 4; ++i) s += w[i] * pA[i * 4 + j];
    K[j] = s;
  }
  return isfinite(K[0]) && isfinite(K[1]) && isfinite(K[2]) && isfinite(K[3]);
}

static ipbench_status reset(void* instance) {
  pole_placement* self = instance;
  self->first = 1;
  self->x_prev_m = self->theta_prev_rad = self->x_dot_mps = self->theta_dot_radps = 0.0;
  return IPBENCH_STATUS_OK;
}

static ipbench_status configure(void* instance, const char* block_yaml, const ipbench_host_config* host,
                                ipbench_config_block* block, const ipbench_controller_context* ctx, char* error,
                                size_t error_size) {
  pole_placement* self = instance;
  (void)block_yaml; /* the host's typed reads below validate and echo every key */
  if (!IPBENCH_PLUGIN_HAS_FIELD(host, ipbench_host_config, error_message) ||
      !IPBENCH_PLUGIN_HAS_FIELD(ctx, ipbench_controller_context, x_ref_preview_samples)) {
    snprintf(error, error_size, "pole_placement_c needs the config callbacks and context of plugin ABI 2.0");
    return IPBENCH_STATUS_CONFIG_ERROR;
  }
  /* Written for the 4-state cart-pole (x, x_dot, theta, theta_dot): an ABI 2.1 host says how many states it has. */
  if (IPBENCH_PLUGIN_HAS_FIELD(ctx, ipbench_controller_context, output_matrix_n) && ctx->num_states != 4) {
    snprintf(error, error_size, "pole_placement_c needs the 4-state cart-pole design model, this one has %d states",
             (int)ctx->num_states);
    return IPBENCH_STATUS_DESIGN_ERROR;
  }
  /* A failed read returns its status and the host keeps its own "FILE:LINE: KEY: ..." message: pass it on. */
  const ipbench_range positive = {0.0, INFINITY, 1, 1};
  double poles[4];
  ipbench_status s = host->get_matrix(block, "poles", 1, 4, NULL, poles);
  if (s == IPBENCH_STATUS_OK) s = host->get_double(block, "derivative_filter_s", NULL, &positive, &self->tau_s);
  if (s == IPBENCH_STATUS_OK) s = host->finish(block);
  if (s != IPBENCH_STATUS_OK) return s;

  self->x_index = self->theta_index = -1;
  for (int i = 0; i < ctx->num_outputs; ++i) {
    if (strcmp(ctx->output_names[i], "x") == 0) self->x_index = i;
    if (strcmp(ctx->output_names[i], "theta") == 0) self->theta_index = i;
  }
  if (self->x_index < 0 || self->theta_index < 0) {
    snprintf(error, error_size, "pole_placement_c needs sensors.outputs to contain x and theta");
    return IPBENCH_STATUS_CONFIG_ERROR;
  }
  if (!ackermann(ctx->A, ctx->B, poles, self->K)) {
    snprintf(error, error_size, "the design model (A, B) is not controllable, Ackermann's formula has no solution");
    return IPBENCH_STATUS_DESIGN_ERROR;
  }
  self->dt_s = ctx->control_period_s;
  return reset(self);
}

static ipbench_status compute(void* instance, const ipbench_step_input* in, double* u_N) {
  pole_placement* self = instance;
  const double x = in->y[self->x_index], theta = in->y[self->theta_index];
  if (!self->first) {
    const double a = self->dt_s / (self->tau_s + self->dt_s);
    self->x_dot_mps += a * ((x - self->x_prev_m) / self->dt_s - self->x_dot_mps);
    self->theta_dot_radps += a * ((theta - self->theta_prev_rad) / self->dt_s - self->theta_dot_radps);
  }
  self->first = 0;
  self->x_prev_m = x;
  self->theta_prev_rad = theta;
  const double* K = self->K;
  *u_N = -(K[0] * (x - in->x_ref_m) + K[1] * self->x_dot_mps + K[2] * theta + K[3] * self->theta_dot_radps);
  return isfinite(*u_N) ? IPBENCH_STATUS_OK : IPBENCH_STATUS_FAILED;
}

/* The gain as the design report's YAML (docs/plugins.md); %.17g reads back as the same double. */
static ipbench_status design_report(void* instance, char* buffer, size_t buffer_size, size_t* length) {
  const pole_placement* self = instance;
  const int n = snprintf(buffer, buffer_size,
                         "gains:\n"
                         "  - name: K\n"
                         "    matrix: {rows: 1, cols: 4, data: [%.17g, %.17g, %.17g, %.17g]}\n"
                         "scalars: []\n"
                         "reads_true_state: false\n"
                         "warnings: []\n",
                         self->K[0], self->K[1], self->K[2], self->K[3]);
  if (n < 0) {
    snprintf(((pole_placement*)instance)->error, sizeof self->error, "cannot format the design report");
    return IPBENCH_STATUS_EXCEPTION;
  }
  *length = (size_t)n;
  return IPBENCH_STATUS_OK;
}

static const char* last_error(void* instance) { return ((pole_placement*)instance)->error; }

IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void) {
  static const ipbench_plugin table = {
      sizeof(ipbench_plugin),
      IPBENCH_PLUGIN_ABI_MAJOR,
      IPBENCH_PLUGIN_ABI_MINOR,
      "pole_placement_c",
      "pole placement with filtered derivatives, in C (example plugin)",
      kDefaults,
      create,
      destroy,
      configure,
      reset,
      compute,
      design_report,
      NULL, /* run_statistics: optional, this controller counts nothing */
      last_error,
      0, /* capabilities (ABI 2.1): it never reads the true state */
  };
  return &table;
}
