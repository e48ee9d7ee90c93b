/* Counts MuJoCo physics steps across a whole process tree (ipbench's forked workers included), for the closing
 * measurements of how many steps a job simulates: LD_PRELOAD=build/libcount_mj_steps.so IPBENCH_STEP_COUNTER=FILE
 * ipbench ...; FILE then holds the count (8 bytes, little-endian) and `tools/count_mj_steps.sh` prints it. The
 * counter lives in a shared file mapping that fork() keeps, so workers that leave with _exit() still count. A
 * measurement aid only: nothing of ipbench links it. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

typedef struct mjModel_ mjModel;
typedef struct mjData_ mjData;

static uint64_t* counter;
static void (*real_mj_step)(const mjModel*, mjData*);

__attribute__((constructor)) static void open_counter(void) {
  const char* path = getenv("IPBENCH_STEP_COUNTER");
  if (!path) return;
  const int fd = open(path, O_RDWR | O_CREAT, 0644);
  if (fd < 0) return;
  if (ftruncate(fd, sizeof(uint64_t)) == 0) {
    void* p = mmap(NULL, sizeof(uint64_t), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    if (p != MAP_FAILED) counter = (uint64_t*)p;
  }
  close(fd);
}

void mj_step(const mjModel* m, mjData* d) {
  if (!real_mj_step) real_mj_step = (void (*)(const mjModel*, mjData*))dlsym(RTLD_NEXT, "mj_step");
  if (counter) __atomic_fetch_add(counter, 1, __ATOMIC_RELAXED);
  real_mj_step(m, d);
}
