#define _POSIX_C_SOURCE 200809L
/* Plugins that fail while they load, one per HOSTILE_* mode: the host loads each the first time in a worker
 * process, so ipbench names the plugin and what happened in one line (exit 2) instead of dying with it.
 *   HOSTILE_DATA_ENTRY   the entry symbol is a data object, not a function (calling it faults)
 *   HOSTILE_ABORT_CTOR   a load-time constructor calls abort()
 *   HOSTILE_HANG_CTOR    a load-time constructor never returns
 *   HOSTILE_SEGV_ENTRY   the entry point dereferences a null pointer */
#if defined(HOSTILE_DATA_ENTRY)
/* Named like the entry point, but an array in a non-executable data segment. */
__attribute__((visibility("default"))) const unsigned char ipbench_plugin_entry[64] = {0xff, 0xff, 0xff, 0xff};
#else
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#define ipbench_plugin_entry example_plugin_entry
#include "../../examples/plugin_c/pole_placement.c"
#undef ipbench_plugin_entry

#if defined(HOSTILE_ABORT_CTOR)
__attribute__((constructor)) static void hostile_abort(void) { abort(); }
#elif defined(HOSTILE_HANG_CTOR)
__attribute__((constructor)) static void hostile_hang(void) {
  for (;;) pause();
}
#endif

IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void);

IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void) {
#if defined(HOSTILE_SEGV_ENTRY)
  volatile int* nowhere = NULL;
  *nowhere = 1;
#endif
  return example_plugin_entry();
}
#endif
