#include "engine/process_pool.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <new>
#include <stdexcept>
#include <type_traits>

#include "api/config.hpp"
#include "control/riccati.hpp"
#include "plant/cartpole_plant.hpp"
#include "sim/run_watch.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define IPBENCH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IPBENCH_ASAN 1
#endif
#endif

namespace ipbench::engine {

namespace {
ForkHooks& fork_hooks_storage() {
  static ForkHooks hooks;
  return hooks;
}
ForkHooks fork_hooks() { return fork_hooks_storage(); }
}  // namespace

void set_fork_hooks(ForkHooks hooks) { fork_hooks_storage() = hooks; }

const char* isolation_name(Isolation i) { return i == Isolation::process ? "process" : "none"; }

namespace {

// ---- bytes -------------------------------------------------------------------------------------------------

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    out_ += s;
  }
  void doubles(const std::vector<double>& v) {
    pod<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  void matrix(const Eigen::MatrixXd& m) {
    pod<std::int64_t>(m.rows());
    pod<std::int64_t>(m.cols());
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) pod(m(i, j));
  }
  std::string take() { return std::move(out_); }
  void reserve(std::size_t bytes) { out_.reserve(bytes); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <class T>
  T pod() {
    T v;
    need(sizeof v);
    std::memcpy(&v, in_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  Eigen::MatrixXd matrix() {
    const auto rows = pod<std::int64_t>(), cols = pod<std::int64_t>();
    if (rows < 0 || cols < 0 || rows * cols > (1 << 24)) throw std::runtime_error("worker result: bad matrix size");
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = pod<double>();
    return m;
  }
  std::vector<double> doubles() {
    const auto n = pod<std::uint64_t>();
    need(n * sizeof(double));
    std::vector<double> v(n);
    std::memcpy(v.data(), in_.data() + pos_, n * sizeof(double));
    pos_ += n * sizeof(double);
    return v;
  }

 private:
  void need(std::size_t n) const {
    if (pos_ + n > in_.size()) throw std::runtime_error("worker result truncated");
  }
  const std::string& in_;
  std::size_t pos_ = 0;
};

// ---- frames between parent and worker ----------------------------------------------------------------------

enum FrameKind : std::uint32_t {
  frame_result = 1,
  frame_config_error = 2,
  frame_plant_error = 3,
  frame_design_error = 4,
  frame_other_error = 5,
  frame_out_of_memory = 6,
};

struct FrameHeader {
  std::uint32_t kind;
  std::uint32_t retire;  // the worker exits after this frame (its memory grew too much to trust it further)
  std::uint64_t item;
  std::uint64_t length;
};

bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (r == 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// ---- shared memory: one slot per worker --------------------------------------------------------------------

struct Slot {
  sim::RunWatch watch;
  std::atomic<int> crash_signal{0};
  std::atomic<int> near_memory_limit{0};  // the crash came with the address space at its limit
  std::atomic<int> read_true_state{0};    // the crash was a read of sim::true_state_guard(): an undeclared true_state
  std::atomic<std::int64_t> memory_limit_bytes{0};  // the worker's soft RLIMIT_AS now (0: none)
};

Slot* g_slot = nullptr;  // this worker's slot (in a worker only)

// The worker's address-space limit (soft RLIMIT_AS): what it started with + control.worker_memory_MiB for the
// controller + the harness's grant for the runs of the item in progress (sim::grant_run_memory, sized by
// sim::run_memory_bytes and bounded by control.trace_memory_MiB at scenario load). The grant is reset to 0 at the start
// of each item and is the largest run's need within it (the runs of an item are sequential, so many runs do not add
// up to a larger controller budget). The hard limit stays what the worker inherited (normally none) so the soft one
// can be raised; the closed loop holds its unused grant as reserved address space while the controller runs.
struct MemoryLimit {
  bool enabled = false;
  std::int64_t baseline = 0;    // address space when the worker started [bytes]
  std::int64_t controller = 0;  // control.worker_memory_MiB [bytes]
  std::int64_t grant = 0;       // the harness's grant for the current item [bytes]
  rlim_t hard = RLIM_INFINITY;
};
MemoryLimit g_memory;

// Sets the soft limit to baseline + controller + grant (not above the hard limit); false when setrlimit refused.
bool apply_memory_limit() {
  std::int64_t soft = g_memory.baseline + g_memory.controller + g_memory.grant;
  if (g_memory.hard != RLIM_INFINITY && static_cast<rlim_t>(soft) > g_memory.hard) soft = static_cast<std::int64_t>(g_memory.hard);
  const rlimit rl{static_cast<rlim_t>(soft), g_memory.hard};
  if (::setrlimit(RLIMIT_AS, &rl) != 0) return false;
  if (g_slot) g_slot->memory_limit_bytes.store(soft);
  return true;
}

// sim::RunMemoryGrantHook of a worker: the limit grows to cover `bytes` of harness memory for the item's runs.
bool grant_run_memory_hook(std::size_t bytes) {
  if (!g_memory.enabled) return false;
  const std::int64_t b = bytes > static_cast<std::size_t>(std::numeric_limits<std::int64_t>::max() / 4)
                             ? std::numeric_limits<std::int64_t>::max() / 4
                             : static_cast<std::int64_t>(bytes);
  if (b > g_memory.grant) {
    g_memory.grant = b;
    apply_memory_limit();
  }
  return true;
}

// Address space of this process [bytes] from /proc/self/statm, with async-signal-safe calls only.
std::int64_t address_space_bytes() {
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  char buf[64];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return -1;
  std::int64_t pages = 0;
  for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) pages = pages * 10 + (buf[i] - '0');
  return pages * static_cast<std::int64_t>(::sysconf(_SC_PAGESIZE));
}

extern "C" void on_crash_signal(int sig, siginfo_t* info, void* /*context*/) {
  if (g_slot) {
    g_slot->crash_signal.store(sig);
    if ((sig == SIGSEGV || sig == SIGBUS) && info && sim::is_true_state_guard(info->si_addr))
      g_slot->read_true_state.store(1);
    const std::int64_t limit = g_slot->memory_limit_bytes.load();
    if (limit > 0) {
      const std::int64_t used = address_space_bytes();
      if (used >= 0 && used + (64LL << 20) >= limit) g_slot->near_memory_limit.store(1);
    }
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void install_crash_handlers() {
  static char alt_stack[64 * 1024];
  stack_t ss{};
  ss.ss_sp = alt_stack;
  ss.ss_size = sizeof alt_stack;
  ::sigaltstack(&ss, nullptr);  // a stack overflow in a plugin still reaches the handler
  struct sigaction sa {};
  sa.sa_sigaction = on_crash_signal;
  sa.sa_flags = SA_ONSTACK | SA_RESETHAND | SA_SIGINFO;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::sigaction(sig, &sa, nullptr);
}

// ---- the worker ----------------------------------------------------------------------------------------------

[[noreturn]] void worker_main(pid_t supervisor, int cmd_fd, int result_fd, int output_fd, Slot* slot, double memory_MiB,
                              const std::function<std::string(std::size_t)>& work) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the supervisor
  if (::getppid() != supervisor) ::_exit(0);  // it died before the line above took effect
  ::dup2(output_fd, STDOUT_FILENO);
  ::dup2(output_fd, STDERR_FILENO);
  ::close(output_fd);
  // Ctrl-C and kill of the process group are the supervisor's to handle; workers die with it (PDEATHSIG).
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_IGN);
  ::signal(SIGPIPE, SIG_IGN);
  g_slot = slot;
  const std::int64_t baseline = address_space_bytes();
  slot->memory_limit_bytes.store(0);
  g_memory = MemoryLimit{};
#if !defined(IPBENCH_ASAN)
  // ASan reserves terabytes of shadow address space, so no address-space limit under it.
  rlimit inherited{};
  if (baseline > 0 && std::isfinite(memory_MiB) && ::getrlimit(RLIMIT_AS, &inherited) == 0) {
    g_memory.baseline = baseline;
    g_memory.controller = static_cast<std::int64_t>(memory_MiB * 1048576.0);
    g_memory.hard = inherited.rlim_max;
    g_memory.enabled = apply_memory_limit();
  }
#else
  (void)memory_MiB;
#endif
  sim::set_run_memory_grant_hook(grant_run_memory_hook);
  slot->read_true_state.store(0);
  install_crash_handlers();
  sim::set_active_watch(&slot->watch);
  for (;;) {
    std::uint64_t item = 0;
    if (!read_all(cmd_fd, &item, sizeof item)) ::_exit(0);
    if (g_memory.enabled && g_memory.grant != 0) {
      // Each item starts with the controller's budget alone; its runs grant the harness's memory again.
      g_memory.grant = 0;
      apply_memory_limit();
    }
    FrameHeader h{frame_result, 0, item, 0};
    std::string payload;
    try {
      payload = work(static_cast<std::size_t>(item));
    } catch (const std::bad_alloc&) {
      h.kind = frame_out_of_memory;
      payload = "ran out of memory (std::bad_alloc)";
    } catch (const ConfigError& e) {
      h.kind = frame_config_error;
      payload = e.what();
    } catch (const plant::PlantError& e) {
      h.kind = frame_plant_error;
      payload = e.what();
    } catch (const control::DesignError& e) {
      h.kind = frame_design_error;
      payload = e.what();
    } catch (const std::exception& e) {
      h.kind = frame_other_error;
      payload = e.what();
    } catch (...) {
      h.kind = frame_other_error;
      payload = "an exception that is not a std::exception";
    }
    slot->watch.phase.store(sim::RunWatch::idle);
    // A controller that leaked or ran out of memory must not cost the next item its memory: start afresh. What the
    // worker holds beyond its start, less the result about to be sent (the harness's), against the controller's budget.
    const std::int64_t used = address_space_bytes() - static_cast<std::int64_t>(payload.capacity());
    if (h.kind == frame_out_of_memory || (g_memory.enabled && used > baseline + g_memory.controller / 2)) h.retire = 1;
    h.length = payload.size();
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    if (!write_all(result_fd, &h, sizeof h) || !write_all(result_fd, payload.data(), payload.size())) ::_exit(3);
    if (h.retire) ::_exit(0);
  }
}

// ---- the supervisor ------------------------------------------------------------------------------------------

struct Worker {
  pid_t pid = -1;
  int cmd_fd = -1, result_fd = -1, output_fd = -1;
  std::optional<std::size_t> item;  // running
  std::string frame;                // bytes of the frame being received
  std::string output_line;          // forwarded output not yet ended by a newline
  bool killed_for_deadline = false;
  WorkerFailure kill_reason;
};

std::string signal_text(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  const char* desc = sigdescr_np(sig);
  return fmt::format("SIG{} ({})", abbrev ? abbrev : std::to_string(sig).c_str(), desc ? desc : "unknown signal");
}

double run_time_s(const sim::RunWatch& w) {
  const int phase = w.phase.load();
  return phase == sim::RunWatch::computing || phase == sim::RunWatch::running ? w.t_s.load()
                                                                                : std::numeric_limits<double>::quiet_NaN();
}

std::string where_text(const sim::RunWatch& w) {
  switch (w.phase.load()) {
    case sim::RunWatch::configuring: return "in configure()";
    case sim::RunWatch::reporting: return "in design_report()";
    case sim::RunWatch::computing: return fmt::format("in compute() at t = {:.3f} s", w.t_s.load());
    case sim::RunWatch::running: return fmt::format("in the closed loop after t = {:.3f} s", w.t_s.load());
    default: return "outside configure() and compute()";
  }
}

class Supervisor {
 public:
  Supervisor(std::size_t count, const std::function<std::string(std::size_t)>& work, const WorkOptions& opts,
             const IsolationOptions& iso, const std::function<void(std::size_t, const IsolatedResult&)>& on_done)
      : count_(count), work_(work), opts_(opts), iso_(iso), on_done_(on_done), results_(count),
        progress_(opts, count) {
    const int jobs = static_cast<int>(std::clamp<std::size_t>(static_cast<std::size_t>(resolve_jobs(opts.jobs)), 1,
                                                              std::max<std::size_t>(count, 1)));
    workers_.resize(static_cast<std::size_t>(jobs));
    void* mem = ::mmap(nullptr, sizeof(Slot) * workers_.size(), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS,
                       -1, 0);
    if (mem == MAP_FAILED) throw std::runtime_error(std::string("cannot map worker memory: ") + std::strerror(errno));
    slots_ = static_cast<Slot*>(mem);
    for (std::size_t k = 0; k < workers_.size(); ++k) new (&slots_[k]) Slot();
    out_ = iso.worker_output ? iso.worker_output : &std::cerr;
    // An item handed to a worker that died a moment before must not kill the supervisor: EPIPE, not SIGPIPE.
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    ::sigaction(SIGPIPE, &ignore, &saved_sigpipe_);
  }

  ~Supervisor() {
    for (std::size_t k = 0; k < workers_.size(); ++k) stop(k, true);
    ::munmap(slots_, sizeof(Slot) * workers_.size());
    ::sigaction(SIGPIPE, &saved_sigpipe_, nullptr);
  }

  std::vector<IsolatedResult> run() {
    while (finished_ < count_) {
      const bool stopping = error_ || (opts_.cancel && opts_.cancel->load());
      for (std::size_t k = 0; k < workers_.size(); ++k) {
        Worker& w = workers_[k];
        if (w.item || stopping || next_ >= count_) continue;
        if (w.pid < 0) spawn(k);
        dispatch(k, next_++);
      }
      if (stopping && busy() == 0) break;
      wait_and_handle();
      check_deadlines();
      progress_.update(finished_);
    }
    progress_.finish();
    for (std::size_t k = 0; k < workers_.size(); ++k) stop(k, false);
    if (dropped_output_ > 0)
      *out_ << fmt::format("ipbench: {} more bytes of worker output not shown\n", dropped_output_) << std::flush;
    if (error_) rethrow();
    if (finished_ < count_) throw WorkCancelled(fmt::format("cancelled after {} of {} {}", finished_, count_, opts_.unit));
    return std::move(results_);
  }

 private:
  std::size_t busy() const {
    std::size_t n = 0;
    for (const auto& w : workers_) n += w.item.has_value();
    return n;
  }

  void spawn(std::size_t k) {
    int cmd[2], res[2], out[2];
    if (::pipe2(cmd, O_CLOEXEC) != 0 || ::pipe2(res, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("cannot create worker pipes: ") + std::strerror(errno));
    Slot* slot = &slots_[k];
    slot->~Slot();
    new (slot) Slot();
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    const pid_t supervisor = ::getpid();
    const ForkHooks hooks = fork_hooks();
    if (hooks.before) hooks.before();
    const pid_t pid = ::fork();
    if (pid != 0 && hooks.after_in_parent) hooks.after_in_parent();
    if (pid < 0) throw std::runtime_error(std::string("cannot fork a worker: ") + std::strerror(errno));
    if (pid == 0) {
      if (hooks.after_in_child) hooks.after_in_child();
      // The worker keeps only its own three pipe ends: a sibling's open ends would hide that sibling's death.
      for (const Worker& other : workers_)
        for (int fd : {other.cmd_fd, other.result_fd, other.output_fd})
          if (fd >= 0) ::close(fd);
      ::close(cmd[1]);
      ::close(res[0]);
      ::close(out[0]);
      worker_main(supervisor, cmd[0], res[1], out[1], slot, iso_.worker_memory_MiB, work_);
    }
    ::close(cmd[0]);
    ::close(res[1]);
    ::close(out[1]);
    Worker& w = workers_[k];
    w = Worker{};
    w.pid = pid;
    w.cmd_fd = cmd[1];
    w.result_fd = res[0];
    w.output_fd = out[0];
    ::fcntl(w.result_fd, F_SETFL, O_NONBLOCK);
    ::fcntl(w.output_fd, F_SETFL, O_NONBLOCK);
  }

  void dispatch(std::size_t k, std::size_t item) {
    Worker& w = workers_[k];
    w.item = item;
    slots_[k].watch.phase.store(sim::RunWatch::idle);  // the item's idle time starts now
    slots_[k].watch.phase_start_ns.store(sim::monotonic_ns());
    const std::uint64_t i = item;
    if (!write_all(w.cmd_fd, &i, sizeof i)) {
      // The worker is gone already (it retired, or died between items): reap it and give the item to a new one.
      reap(k);
      spawn(k);
      w.item = item;
      if (!write_all(workers_[k].cmd_fd, &i, sizeof i))
        throw std::runtime_error(std::string("cannot reach a new worker: ") + std::strerror(errno));
    }
  }

  void wait_and_handle() {
    std::vector<pollfd> fds;
    std::vector<std::pair<std::size_t, bool>> owner;  // worker, is the output pipe
    for (std::size_t k = 0; k < workers_.size(); ++k) {
      const Worker& w = workers_[k];
      if (w.pid < 0) continue;
      fds.push_back({w.result_fd, POLLIN, 0});
      owner.emplace_back(k, false);
      if (w.output_fd >= 0) {
        fds.push_back({w.output_fd, POLLIN, 0});
        owner.emplace_back(k, true);
      }
    }
    if (fds.empty()) return;
    const int n = ::poll(fds.data(), fds.size(), 20);
    if (n <= 0) return;
    for (std::size_t f = 0; f < fds.size(); ++f) {
      if (!(fds[f].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const auto [k, is_output] = owner[f];
      if (workers_[k].pid < 0) continue;
      if (is_output) read_output(k);
      else read_results(k);
    }
  }

  void read_output(std::size_t k) {
    Worker& w = workers_[k];
    char buf[65536];
    for (;;) {
      const ssize_t r = ::read(w.output_fd, buf, sizeof buf);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) {
        if (r == 0) {
          ::close(w.output_fd);
          w.output_fd = -1;
        }
        return;
      }
      forward(w, std::string_view(buf, static_cast<std::size_t>(r)));
    }
  }

  // Shows the first lines a worker prints (a plugin's debug output) and counts the rest: a controller that floods
  // stdout neither fills the terminal nor blocks on a full pipe.
  void forward(Worker& w, std::string_view data) {
    for (char c : data) {
      if (c != '\n') {
        if (w.output_line.size() < 512) w.output_line += c;
        continue;
      }
      if (forwarded_lines_ < kMaxForwardedLines) {
        const std::string label =
            w.item ? (iso_.label ? iso_.label(*w.item) : fmt::format("item {}", *w.item)) : std::string("worker");
        *out_ << "[" << label << "] " << w.output_line << "\n";
        ++forwarded_lines_;
      } else {
        dropped_output_ += w.output_line.size() + 1;
      }
      w.output_line.clear();
    }
    out_->flush();
  }

  void read_results(std::size_t k) {
    Worker& w = workers_[k];
    char buf[1 << 16];
    for (;;) {
      const ssize_t r = ::read(w.result_fd, buf, sizeof buf);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) break;  // EAGAIN: the rest later
      if (r == 0) {
        worker_died(k);
        return;
      }
      w.frame.append(buf, static_cast<std::size_t>(r));
      while (w.frame.size() >= sizeof(FrameHeader)) {
        FrameHeader h;
        std::memcpy(&h, w.frame.data(), sizeof h);
        if (w.frame.size() < sizeof h + h.length) break;
        std::string payload = w.frame.substr(sizeof h, h.length);
        w.frame.erase(0, sizeof h + h.length);
        if (!w.item || *w.item != h.item) throw std::logic_error("worker answered for an item it was not given");
        // The worker flushed its output before the frame: read it now, while it is still this item's.
        if (w.output_fd >= 0) read_output(k);
        if (!w.output_line.empty()) forward(w, "\n");
        w.item.reset();
        complete(h.item, static_cast<FrameKind>(h.kind), std::move(payload));
        if (h.retire) {
          reap(k);
          return;
        }
      }
    }
  }

  void complete(std::size_t item, FrameKind kind, std::string payload) {
    IsolatedResult& r = results_[item];
    if (kind == frame_result) {
      r.bytes = std::move(payload);
    } else if (kind == frame_out_of_memory) {
      r.failure = WorkerFailure{sim::FailureReason::controller_out_of_memory, payload};
    } else {
      if (item < error_index_) {
        error_index_ = item;
        error_kind_ = kind;
        error_message_ = payload;
      }
      error_ = true;
    }
    ++finished_;
    if (kind != frame_config_error && kind != frame_plant_error && kind != frame_design_error && kind != frame_other_error &&
        on_done_)
      on_done_(item, r);
  }

  void fail_item(std::size_t item, WorkerFailure failure) {
    results_[item].failure = std::move(failure);
    ++finished_;
    if (on_done_) on_done_(item, results_[item]);
  }

  // The worker's result pipe closed: it exited or died. Its item, if any, failed with the reason of its death.
  void worker_died(std::size_t k) {
    Worker& w = workers_[k];
    const std::optional<std::size_t> item = w.item;
    const Slot& slot = slots_[k];
    const std::string where = where_text(slot.watch);
    const double t_s = run_time_s(slot.watch);
    const bool near_limit = slot.near_memory_limit.load() != 0;
    const bool read_true_state = slot.read_true_state.load() != 0;
    const int status = reap(k);
    if (!item) return;
    WorkerFailure f;
    if (WIFSIGNALED(status)) {
      const int sig = WTERMSIG(status);
      if (near_limit) {
        f = {sim::FailureReason::controller_out_of_memory,
             fmt::format("{} {} with the address space at the worker's limit (control.worker_memory_MiB = {:g})",
                         signal_text(sig), where, iso_.worker_memory_MiB)};
      } else if (sig == SIGKILL) {
        f = {sim::FailureReason::controller_out_of_memory,
             fmt::format("worker killed by SIGKILL {} (not by ipbench: the kernel's out-of-memory killer?)", where)};
      } else if (read_true_state) {
        f = {sim::FailureReason::controller_crashed,
             fmt::format("worker died from {} {}: the controller read the true state (StepInput::true_state) without "
                         "declaring that it reads it (IPBENCH_CAPABILITY_READS_TRUE_STATE, docs/plugins.md)",
                         signal_text(sig), where)};
      } else {
        f = {sim::FailureReason::controller_crashed, fmt::format("worker died from {} {}", signal_text(sig), where)};
      }
    } else {
      f = {sim::FailureReason::controller_crashed,
           fmt::format("worker exited with status {} {} before returning a result", WEXITSTATUS(status), where)};
    }
    f.t_s = t_s;
    fail_item(*item, std::move(f));
  }

  void check_deadlines() {
    const std::int64_t now = sim::monotonic_ns();
    for (std::size_t k = 0; k < workers_.size(); ++k) {
      Worker& w = workers_[k];
      if (w.pid < 0 || !w.item) continue;
      const sim::RunWatch& watch = slots_[k].watch;
      const int phase = watch.phase.load(std::memory_order_acquire);
      const double phase_s = static_cast<double>(now - watch.phase_start_ns.load()) * 1e-9;
      const double run_s = static_cast<double>(now - watch.run_start_ns.load()) * 1e-9;
      const double phase_limit = watch.phase_deadline_s.load(), run_limit = watch.run_deadline_s.load();
      std::string detail;
      if (phase == sim::RunWatch::computing && phase_s > phase_limit)
        detail = fmt::format("compute() at t = {:.3f} s still running after {:.3g} s (control.step_deadline_s = {:g} s)",
                             watch.t_s.load(), phase_s, phase_limit);
      else if ((phase == sim::RunWatch::configuring || phase == sim::RunWatch::reporting) && phase_s > phase_limit)
        detail = fmt::format("{} still running after {:.3g} s (control.configure_deadline_s = {:g} s)",
                             phase == sim::RunWatch::configuring ? "configure()" : "design_report()", phase_s, phase_limit);
      else if ((phase == sim::RunWatch::computing || phase == sim::RunWatch::running) && run_s > run_limit)
        detail = fmt::format("the run was still going at t = {:.3f} s after {:.3g} s (control.run_deadline_s = {:g} s)",
                             watch.t_s.load(), run_s, run_limit);
      else if (phase == sim::RunWatch::idle && phase_s > iso_.idle_deadline_s)
        detail = fmt::format("the item spent {:.3g} s outside configure(), compute() and its runs (in a controller's "
                             "reset() or destructor?) (control.configure_deadline_s = {:g} s)",
                             phase_s, iso_.idle_deadline_s);
      if (detail.empty()) continue;
      const std::size_t item = *w.item;
      const double t_s = run_time_s(watch);
      ::kill(w.pid, SIGKILL);
      reap(k);
      fail_item(item, {sim::FailureReason::controller_timeout, detail, t_s});
    }
  }

  // Waits for worker k to end and closes its pipes; returns its wait status.
  int reap(std::size_t k) {
    Worker& w = workers_[k];
    if (w.output_fd >= 0) read_output(k);
    if (!w.output_line.empty()) forward(w, "\n");
    int status = 0;
    if (w.pid > 0)
      while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
    for (int* fd : {&w.cmd_fd, &w.result_fd, &w.output_fd})
      if (*fd >= 0) {
        ::close(*fd);
        *fd = -1;
      }
    w.pid = -1;
    w.item.reset();
    w.frame.clear();
    return status;
  }

  void stop(std::size_t k, bool force) {
    Worker& w = workers_[k];
    if (w.pid < 0) return;
    if (force || w.item) ::kill(w.pid, SIGKILL);
    ::close(w.cmd_fd);  // EOF: an idle worker exits
    w.cmd_fd = -1;
    reap(k);
  }

  [[noreturn]] void rethrow() const {
    switch (error_kind_) {
      case frame_config_error: throw ConfigError(error_message_);
      case frame_plant_error: throw plant::PlantError(error_message_);
      case frame_design_error: throw control::DesignError(error_message_);
      default: throw std::runtime_error(error_message_);
    }
  }

  static constexpr std::size_t kMaxForwardedLines = 200;
  std::size_t count_;
  const std::function<std::string(std::size_t)>& work_;
  const WorkOptions& opts_;
  const IsolationOptions& iso_;
  const std::function<void(std::size_t, const IsolatedResult&)>& on_done_;
  std::vector<IsolatedResult> results_;
  std::vector<Worker> workers_;
  Slot* slots_ = nullptr;
  std::ostream* out_ = nullptr;
  ProgressMeter progress_;
  std::size_t next_ = 0, finished_ = 0;
  bool error_ = false;
  std::size_t error_index_ = std::numeric_limits<std::size_t>::max();
  FrameKind error_kind_ = frame_other_error;
  std::string error_message_;
  std::size_t forwarded_lines_ = 0, dropped_output_ = 0;
  struct sigaction saved_sigpipe_ {};
};

}  // namespace

std::vector<IsolatedResult> map_isolated(std::size_t count, const std::function<std::string(std::size_t)>& work,
                                         const WorkOptions& opts, const IsolationOptions& iso,
                                         const std::function<void(std::size_t, const IsolatedResult&)>& on_done) {
  if (count == 0) return {};
  Supervisor s(count, work, opts, iso, on_done);
  return s.run();
}

std::string encode_run(const sim::RunResult& r) {
  static_assert(std::is_trivially_copyable_v<sim::Metrics>);
  Writer w;
  // Sized up front: appending the trace and then growing the string would hold three times the trace's bytes for a
  // moment (sim::run_memory_bytes counts one encoded copy).
  std::size_t size = 256 + sizeof(sim::Metrics) + r.data.size() * sizeof(double) + r.failure_detail.size();
  for (const auto& c : r.columns) size += 8 + c.size();
  for (const auto& stat : r.controller_statistics) size += 16 + stat.first.size();
  w.reserve(size);
  w.pod<std::uint64_t>(r.columns.size());
  for (const auto& c : r.columns) w.str(c);
  w.doubles(r.data);
  w.pod<std::uint64_t>(r.rows);
  w.pod(r.metrics);
  w.pod(static_cast<int>(r.failure));
  w.pod(r.failure_time_s);
  w.str(r.failure_detail);
  w.pod<std::uint64_t>(r.controller_statistics.size());
  for (const auto& [name, v] : r.controller_statistics) {
    w.str(name);
    w.pod(v);
  }
  return w.take();
}

sim::RunResult decode_run(const std::string& bytes) {
  Reader in(bytes);
  sim::RunResult r;
  r.columns.resize(in.pod<std::uint64_t>());
  for (auto& c : r.columns) c = in.str();
  r.data = in.doubles();
  r.rows = in.pod<std::uint64_t>();
  r.metrics = in.pod<sim::Metrics>();
  r.failure = static_cast<sim::FailureReason>(in.pod<int>());
  r.failure_time_s = in.pod<double>();
  r.failure_detail = in.str();
  r.controller_statistics.resize(in.pod<std::uint64_t>());
  for (auto& [name, v] : r.controller_statistics) {
    name = in.str();
    v = in.pod<double>();
  }
  return r;
}

sim::RunResult failed_run(const WorkerFailure& f) {
  sim::RunResult r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.metrics.settling_time_s = nan;
  r.failure = f.reason;
  r.failure_time_s = f.t_s;
  r.failure_detail = f.detail;
  return r;
}

std::string encode_linear_design(const DesignReport& r) {
  Writer w;
  w.pod<std::uint8_t>(r.reads_true_state);
  w.pod<std::uint8_t>(r.state_space.has_value());
  w.pod<std::uint8_t>(r.time_base.discrete);
  w.pod<double>(r.time_base.period_s);
  if (r.state_space) {
    w.matrix(r.state_space->A);
    w.matrix(r.state_space->B);
    w.matrix(r.state_space->C);
    w.matrix(r.state_space->D);
  }
  return w.take();
}

DesignReport decode_linear_design(const std::string& bytes) {
  Reader in(bytes);
  DesignReport r;
  r.reads_true_state = in.pod<std::uint8_t>() != 0;
  const bool has_state_space = in.pod<std::uint8_t>() != 0;
  r.time_base.discrete = in.pod<std::uint8_t>() != 0;
  r.time_base.period_s = in.pod<double>();
  if (has_state_space) {
    control::StateSpace k;
    k.A = in.matrix();
    k.B = in.matrix();
    k.C = in.matrix();
    k.D = in.matrix();
    r.state_space = k;
  }
  return r;
}

Codec<sim::RunResult> run_codec() {
  return {encode_run, decode_run, [](std::size_t, const WorkerFailure& f) { return failed_run(f); }};
}

}  // namespace ipbench::engine
