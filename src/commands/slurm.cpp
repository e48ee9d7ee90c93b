#include "commands/slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "api/config.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"

extern char** environ;

namespace ipbench::commands {
using ipbench::outputs::OutputLock;
using ipbench::outputs::version_line;
using ipbench::outputs::write_file_atomic;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// Options of the sharded subcommands that take no value; every other --option takes one (`--x v` or `--x=v`).
const std::set<std::string> kFlags = {"--no-figures", "--resume", "--front"};
// Set by ipbench slurm itself for every task.
const std::set<std::string> kOwn = {"--out", "--shard", "--jobs"};
const std::set<std::string> kSubcommands = {"table4", "sweep", "tune", "stress"};

// One element of ARGS: an option with its value, or a positional (name empty).
struct Arg {
  std::string name, value;
  bool has_value = false;
};

std::vector<Arg> split_args(const std::vector<std::string>& args) {
  std::vector<Arg> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() < 2 || a[0] != '-') {
      out.push_back({"", a, true});
    } else if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      out.push_back({a.substr(0, eq), a.substr(eq + 1), true});
    } else if (kFlags.count(a) || i + 1 == args.size()) {
      out.push_back({a, "", false});
    } else {
      out.push_back({a, args[i + 1], true});
      ++i;
    }
  }
  return out;
}

std::string sh_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string last_line(const std::string& s) {
  std::istringstream in(s);
  std::string line, last;
  while (std::getline(in, line))
    if (!trim(line).empty()) last = trim(line);
  return last;
}

// sbatch reads #SBATCH lines with its own word splitting and expands % in --output: keep such paths plain.
void check_sbatch_path(const std::string& what, const std::string& path) {
  if (path.find_first_of(" \t\r\n\"'%\\") != std::string::npos)
    throw ConfigError(fmt::format("ipbench slurm: {} {}: #SBATCH lines cannot hold spaces, quotes, '%' or "
                                  "backslashes; use a folder without them",
                                  what, path));
}

void check_options(const SlurmOptions& o) {
  if (!kSubcommands.count(o.subcommand))
    throw ConfigError("ipbench slurm: unknown subcommand '" + o.subcommand + "': expected table4, sweep, tune or stress");
  if (o.tasks < 1) throw ConfigError(fmt::format("ipbench slurm: --tasks {}: expected at least 1", o.tasks));
  if (o.out_dir.empty()) throw ConfigError("ipbench slurm: --out DIR is required");
  if (o.time_limit_min < 0)
    throw ConfigError(fmt::format("ipbench slurm: --time-limit {}: expected minutes >= 1", o.time_limit_min));
  if (o.cpus_per_task < 0)
    throw ConfigError(fmt::format("ipbench slurm: --cpus-per-task {}: expected at least 1", o.cpus_per_task));
  if (o.partition.find_first_of(" \t\r\n\"'\\#") != std::string::npos)
    throw ConfigError("ipbench slurm: --partition '" + o.partition + "': not a partition name");
  bool positional = false;
  for (const Arg& a : split_args(o.args)) {
    if (kOwn.count(a.name))
      throw ConfigError("ipbench slurm: " + a.name + " is set for every task by ipbench slurm (--out DIR, --shard K/N, "
                        "--jobs = the task's CPUs); leave it out of the arguments after --");
    positional = positional || a.name.empty();
  }
  if (o.subcommand != "table4" && !positional)
    throw ConfigError("ipbench slurm " + o.subcommand + ": the arguments after -- must name the " +
                      (o.subcommand == "sweep" ? "sweep" : "scenario") + " file");
}

// The first of `names` that is not an executable in PATH ("" when all are).
std::string missing_tool(const std::vector<std::string>& names) {
  const char* env = std::getenv("PATH");
  std::vector<std::string> dirs;
  std::istringstream path(env ? env : "");
  for (std::string d; std::getline(path, d, ':');) dirs.push_back(d.empty() ? "." : d);
  for (const auto& n : names) {
    bool found = false;
    for (const auto& d : dirs) {
      const fs::path p = fs::path(d) / n;
      std::error_code ec;
      if (fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) {
        found = true;
        break;
      }
    }
    if (!found) return n;
  }
  return "";
}

struct ToolResult {
  int code = -1;  ///< exit status; 128 + signal when killed; -1 when it could not be started
  std::string out, err;
};

// Runs a Slurm command (no shell) with `input` on its stdin (a batch script: less than a pipe's buffer),
// stdout and stderr captured apart.
ToolResult run_tool(const std::vector<std::string>& argv, const std::string& input = "") {
  ToolResult r;
  int in_pipe[2], out_pipe[2], err_pipe[2];
  if (::pipe2(in_pipe, O_CLOEXEC) != 0) return {-1, "", argv[0] + ": " + std::strerror(errno)};
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0) {
    for (int fd : {in_pipe[0], in_pipe[1], out_pipe[0], out_pipe[1]}) ::close(fd);
    return {-1, "", argv[0] + ": " + std::strerror(errno)};
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in_pipe[0], 0);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, argv[0].c_str(), &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(in_pipe[0]);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (spawned != 0) {
    for (int fd : {in_pipe[1], out_pipe[0], err_pipe[0]}) ::close(fd);
    return {-1, "", argv[0] + ": " + std::strerror(spawned)};
  }
  // A child that exits without reading must not kill us with SIGPIPE: MSG_NOSIGNAL needs a socket, so ignore it
  // around the write.
  {
    struct sigaction ignore {}, before {};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ignore, &before);
    for (std::size_t at = 0; at < input.size();) {
      const ssize_t n = ::write(in_pipe[1], input.data() + at, input.size() - at);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      at += static_cast<std::size_t>(n);
    }
    ::sigaction(SIGPIPE, &before, nullptr);
  }
  ::close(in_pipe[1]);
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
  return r;
}

// Submits a batch script; returns the job id. sbatch refusing it (a partition that does not exist, a time
// limit above the partition's) is bad input.
std::string submit(std::vector<std::string> argv, const std::string& script) {
  argv.insert(argv.begin(), {"sbatch", "--parsable"});
  argv.push_back(script);
  const ToolResult r = run_tool(argv);
  const std::string id = trim(r.out.substr(0, r.out.find(';')));
  if (r.code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw ConfigError("ipbench slurm: sbatch refused " + script + ": " +
                      (last_line(r.err).empty() ? last_line(r.out) : last_line(r.err)));
  return id;
}

// Asks the controller whether it would take the script (sbatch --test-only: partition, time limit, CPUs), so
// that a refusal is bad input before anything is written.
void test_submission(const std::string& script, const std::string& shown) {
  const ToolResult r = run_tool({"sbatch", "--test-only"}, script);
  if (r.code != 0)
    throw ConfigError("ipbench slurm: sbatch would refuse " + shown + ": " +
                      (last_line(r.err).empty() ? last_line(r.out) : last_line(r.err)));
}

enum class Queue { queued, gone, unknown };

// Whether job `id` (for an array: any of its tasks) is still pending or running. squeue answers "Invalid job
// id" once the controller has forgotten a finished job (MinJobAge), and nothing while it still knows it.
Queue queue_state(const std::string& id, std::string* error) {
  const ToolResult r = run_tool({"squeue", "-h", "-j", id, "-o", "%i"});
  if (r.code == 0) return trim(r.out).empty() ? Queue::gone : Queue::queued;
  if (r.err.find("Invalid job id") != std::string::npos) return Queue::gone;
  *error = "squeue: " + last_line(r.err + r.out);
  return Queue::unknown;
}

// Waits until job `id` has left the queue, calling `on_poll` between two looks. Pauses grow from 1 s to
// poll_max_s so that short jobs are seen finishing soon and long ones do not load the controller. False (with
// `error`) when squeue failed for 5 minutes in a row.
bool wait_for(const std::string& id, double poll_max_s, const std::function<void()>& on_poll, std::string* error) {
  double pause_s = 1.0;
  std::optional<Clock::time_point> failing_since;
  for (;;) {
    switch (queue_state(id, error)) {
      case Queue::gone:
        return true;
      case Queue::queued:
        failing_since.reset();
        break;
      case Queue::unknown:
        if (!failing_since) failing_since = Clock::now();
        if (Clock::now() - *failing_since > std::chrono::minutes(5)) return false;
        break;
    }
    on_poll();
    std::this_thread::sleep_for(std::chrono::duration<double>(pause_s));
    pause_s = std::min(pause_s * 1.5, std::max(1.0, poll_max_s));
  }
}

// The exit status a job wrote to `file`, nullopt while there is none.
std::optional<int> read_status(const fs::path& file) {
  std::ifstream in(file);
  int rc = 0;
  if (in >> rc) return rc;
  return std::nullopt;
}

// "JobState=TIMEOUT Reason=TimeLimit" of a job the controller still knows, "" otherwise.
std::string slurm_says(const std::string& id) {
  const ToolResult r = run_tool({"scontrol", "-o", "show", "job", id});
  if (r.code != 0) return "";
  std::string said;
  std::istringstream words(r.out);
  for (std::string w; words >> w;)
    if (w.rfind("JobState=", 0) == 0 || w.rfind("Reason=", 0) == 0) said += (said.empty() ? "" : " ") + w;
  return said;
}

// Why a job with this status file failed, for the one-line report ("" when it succeeded).
std::string failure(std::optional<int> rc, const fs::path& file, const std::string& id) {
  if (rc && *rc == 0) return "";
  if (rc && *rc == 1) return "exit 1: some runs failed; their results are in the merged output";
  if (rc) return fmt::format("exit {}", *rc);
  const std::string said = slurm_says(id);
  return "no exit status in " + file.string() + ": killed or never started" + (said.empty() ? "" : "; Slurm: " + said);
}

}  // namespace

std::vector<std::string> merge_arguments(const std::string& subcommand, const std::vector<std::string>& args) {
  // The shards record their study (kind, resolved spec, every override and where the spec file is), so the merge
  // needs none of the command's options: only where controller code runs while it writes.
  if (!kSubcommands.count(subcommand))
    throw ConfigError("ipbench slurm: unknown subcommand '" + subcommand + "': expected table4, sweep, tune or stress");
  std::vector<std::string> out;
  for (const Arg& a : split_args(args))
    if (a.name == "--isolation" && a.has_value) out.insert(out.end(), {a.name, a.value});
  return out;
}

fs::path slurm_work_dir(const std::string& subcommand, const std::string& out_dir) {
  // A sweep's and a tuning's DIR is replaced as a unit by its merge (one whole run or the previous one), so its
  // shards and job files live beside it; table4 replaces only DIR/<preset>/.
  return subcommand == "table4" ? fs::path(out_dir) : fs::path(out_dir + ".slurm");
}

SlurmScripts slurm_scripts(const SlurmOptions& o, const std::string& ipbench, const std::string& out_dir,
                           const std::string& work_dir) {
  check_options(o);
  check_sbatch_path("--out", out_dir);
  check_sbatch_path("the working folder", work_dir);
  const std::vector<std::string> merge_args = merge_arguments(o.subcommand, o.args);
  const fs::path dir = slurm_work_dir(o.subcommand, out_dir);
  const std::string shards = (dir / "shards").string(), status = (dir / "slurm" / "status").string();
  const std::string logs = (dir / "slurm" / "logs").string();
  // Relative paths in ARGS (--spec, --plugin, the sweep file) mean what they meant where ipbench slurm ran.
  std::string common = "#SBATCH --chdir=" + work_dir + "\n";
  if (!o.partition.empty()) common += "#SBATCH --partition=" + o.partition + "\n";
  if (o.time_limit_min > 0) common += fmt::format("#SBATCH --time={}\n", o.time_limit_min);
  if (o.cpus_per_task > 0) common += fmt::format("#SBATCH --cpus-per-task={}\n", o.cpus_per_task);
  std::string shown = "ipbench " + o.subcommand;
  std::string run = sh_quote(ipbench) + " " + sh_quote(o.subcommand);
  for (const auto& a : o.args) {
    shown += " " + a;
    run += ' ' + sh_quote(a);
  }
  for (char& c : shown)
    if (c == '\n') c = ' ';
  // The exit status goes to a file on the shared folder as well: without accounting storage (no sacct) the
  // controller forgets a finished job after MinJobAge, and exit 1 is mapped to 0 below.
  const auto write_status = [](const std::string& file) {
    return fmt::format("echo \"$rc\" > {0}.tmp && mv -f {0}.tmp {0}\n", file);
  };
  SlurmScripts s;
  s.array = fmt::format(
      "#!/bin/bash\n"
      "# Written by `ipbench slurm`: {version}.\n"
      "# Task K of N runs shard K/N of\n"
      "#   {shown}\n"
      "# into {shards}/shard-K-of-N.json; merge.sbatch combines them once every task is done.\n"
      "#SBATCH --job-name=ipbench-{sub}\n"
      "#SBATCH --array=1-{n}\n"
      "#SBATCH --output={logs}/%A_%a.out\n"
      "{common}"
      "k=\"$SLURM_ARRAY_TASK_ID\"\n"
      "# --jobs: the CPUs Slurm gave this task (SLURM_CPUS_PER_TASK when --cpus-per-task was asked for, else the\n"
      "# allocation on the node: \"2\", or \"2(x3)\" over several nodes).\n"
      "cpus=\"${{SLURM_CPUS_PER_TASK:-${{SLURM_JOB_CPUS_PER_NODE:-1}}}}\"\n"
      "cpus=\"${{cpus%%[(,]*}}\"\n"
      "{run} --jobs \"$cpus\" --shard \"$k/{n}\" --out {shards_q}\n"
      "rc=$?\n"
      "{status}"
      "# 1 = some runs failed but their results are in the shard (a local run writes its tables and exits 1 too):\n"
      "# the merge still runs, and ipbench slurm reports this task from its status file.\n"
      "if [ \"$rc\" -eq 1 ]; then exit 0; fi\n"
      "exit \"$rc\"\n",
      fmt::arg("version", version_line()), fmt::arg("shown", shown), fmt::arg("shards", shards),
      fmt::arg("sub", o.subcommand), fmt::arg("n", o.tasks), fmt::arg("logs", logs), fmt::arg("common", common),
      fmt::arg("run", run), fmt::arg("shards_q", sh_quote(shards)),
      fmt::arg("status", write_status(sh_quote(status) + "/task-\"$k\".rc")));
  std::string merge = sh_quote(ipbench) + " merge " + sh_quote(shards) + " --out " + sh_quote(out_dir);
  for (const auto& a : merge_args) merge += ' ' + sh_quote(a);
  s.merge = fmt::format(
      "#!/bin/bash\n"
      "# Written by `ipbench slurm`: {version}.\n"
      "# Combines the {n} shards of\n"
      "#   {shown}\n"
      "# into {dir}, the same files as that command with --out {dir} writes. Submitted with\n"
      "# --dependency=afterok:<array job> --kill-on-invalid-dep=yes.\n"
      "#SBATCH --job-name=ipbench-{sub}-merge\n"
      "#SBATCH --output={logs}/%j_merge.out\n"
      "{common}"
      "{merge}\n"
      "rc=$?\n"
      "{status}"
      "exit \"$rc\"\n",
      fmt::arg("version", version_line()), fmt::arg("n", o.tasks), fmt::arg("shown", shown), fmt::arg("dir", out_dir),
      fmt::arg("sub", o.subcommand), fmt::arg("logs", logs), fmt::arg("common", common), fmt::arg("merge", merge),
      fmt::arg("status", write_status(sh_quote(status + "/merge.rc"))));
  return s;
}

int command_slurm(const SlurmOptions& o, std::ostream& log) {
  const auto started = Clock::now();
  // Everything that can be bad input is checked before anything is written or submitted.
  check_options(o);
  if (const std::string t = missing_tool({"sbatch", "squeue", "scontrol", "scancel"}); !t.empty())
    throw ConfigError("ipbench slurm: " + t + " not found in PATH (install the Slurm client commands, or run on a "
                      "login node of the cluster)");
  std::error_code ec;
  const fs::path self = o.ipbench.empty() ? fs::read_symlink("/proc/self/exe", ec) : fs::path(o.ipbench);
  if (self.empty() || !self.is_absolute())
    throw ConfigError("ipbench slurm: cannot tell the ipbench binary's absolute path for the jobs");
  const fs::path dir = fs::absolute(o.out_dir).lexically_normal();
  const fs::path work = fs::current_path();
  const SlurmScripts scripts = slurm_scripts(o, self.string(), dir.string(), work.string());
  const fs::path slurm_dir = slurm_work_dir(o.subcommand, dir.string()) / "slurm", status_dir = slurm_dir / "status",
                 logs = slurm_dir / "logs";
  test_submission(scripts.array, (slurm_dir / "array.sbatch").string());
  test_submission(scripts.merge, (slurm_dir / "merge.sbatch").string());
  const fs::path shards = slurm_work_dir(o.subcommand, dir.string()) / "shards", jobs_file = slurm_dir / "jobs.txt";
  // A second submission into the same DIR would clear the shards under the first one's tasks.
  {
    std::ifstream in(jobs_file);
    std::string array, merge, error;
    if (in >> array >> merge)
      for (const auto& id : {array, merge})
        if (queue_state(id, &error) == Queue::queued)
          throw ConfigError("ipbench slurm: " + dir.string() + ": jobs " + array + " and " + merge +
                            " of an earlier ipbench slurm are still queued or running; wait for them or scancel them");
  }

  // What this call creates, removed again when sbatch refuses the array (bad input leaves nothing behind).
  std::vector<fs::path> created;
  const fs::path base = slurm_work_dir(o.subcommand, dir.string());
  for (const auto& d : {base, slurm_dir, shards})
    if (!fs::exists(d, ec)) created.push_back(d);
  for (const auto& d : {status_dir, logs, shards}) {
    fs::create_directories(d, ec);
    if (ec) throw outputs::io_error(d.string(), "cannot create the folder", ec.value());
  }
  std::optional<OutputLock> lock;
  lock.emplace((base / ".slurm.lock").string(), base.string());
  // Shards and exit statuses of an earlier submission must not be mixed into this one (logs are named by job id).
  for (const auto& d : {shards, status_dir})
    for (const auto& e : fs::directory_iterator(d))
      if (d == status_dir || e.path().filename().string().rfind("shard-", 0) == 0) fs::remove(e.path(), ec);
  const std::string array_script = (slurm_dir / "array.sbatch").string();
  const std::string merge_script = (slurm_dir / "merge.sbatch").string();
  write_file_atomic(array_script, scripts.array);
  write_file_atomic(merge_script, scripts.merge);

  std::string array;
  try {
    array = submit({}, array_script);
  } catch (const ConfigError&) {
    lock.reset();
    for (const auto& d : created) fs::remove_all(d, ec);
    throw;
  }
  std::string merge;
  try {
    merge = submit({"--dependency=afterok:" + array, "--kill-on-invalid-dep=yes"}, merge_script);
  } catch (...) {
    run_tool({"scancel", array});
    throw;
  }
  write_file_atomic(jobs_file.string(), array + " " + merge + "\n");
  log << fmt::format("ipbench slurm: submitted array job {} ({} tasks) and merge job {}; logs in {}\n", array, o.tasks,
                     merge, logs.string());
  if (!o.wait) {
    log << fmt::format("ipbench slurm: not waiting; follow with `squeue -j {},{}`, exit statuses in {}\n", array, merge,
                       status_dir.string());
    return 0;
  }

  const auto task_file = [&](int k) { return status_dir / fmt::format("task-{}.rc", k); };
  const auto task_log = [&](int k) { return (logs / fmt::format("{}_{}.out", array, k)).string(); };
  const auto done = [&] {
    int n = 0;
    for (int k = 1; k <= o.tasks; ++k) n += fs::exists(task_file(k), ec) ? 1 : 0;
    return n;
  };
  const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };
  int reported = 0;
  std::string error;
  const auto progress = [&] {
    const int n = done();
    if (n == reported) return;
    reported = n;
    log << fmt::format("ipbench slurm: {} of {} tasks done ({:.0f} s)\n", n, o.tasks, seconds());
  };
  if (!wait_for(array, o.poll_max_s, progress, &error)) {
    log << fmt::format("ipbench slurm: lost Slurm while waiting for array job {}: {}; logs in {}\n", array, error,
                       logs.string());
    return 1;
  }
  // A status file written on another node can take a while to show up on a network filesystem.
  for (int i = 0; i < 30 && done() < o.tasks; ++i) std::this_thread::sleep_for(std::chrono::seconds(2));

  struct Failed {
    std::string job, why, log;
  };
  std::vector<Failed> failed_tasks;
  bool fatal = false;  // a task without a whole shard: the merge cannot run
  for (int k = 1; k <= o.tasks; ++k) {
    const std::optional<int> rc = read_status(task_file(k));
    const std::string job = fmt::format("{}_{}", array, k);
    const std::string why = failure(rc, task_file(k), job);
    if (why.empty()) continue;
    failed_tasks.push_back({job, why, task_log(k)});
    fatal = fatal || !rc || *rc != 1;
  }
  const auto report = [&](const std::string& what, const Failed& f, std::size_t count) {
    log << fmt::format("ipbench slurm: {} {} failed ({}); log: {}{}\n", what, f.job, f.why, f.log,
                       count > 1 ? fmt::format(" ({} of {} tasks failed)", count, o.tasks) : "");
  };
  if (fatal) {
    // Slurm cancels the merge by itself (--kill-on-invalid-dep), at its next scheduling pass; now is sooner.
    run_tool({"scancel", merge});
    report("array task", failed_tasks.front(), failed_tasks.size());
    return 1;
  }
  if (!wait_for(merge, o.poll_max_s, [] {}, &error)) {
    log << fmt::format("ipbench slurm: lost Slurm while waiting for merge job {}: {}; logs in {}\n", merge, error,
                       logs.string());
    return 1;
  }
  const fs::path merge_file = status_dir / "merge.rc";
  for (int i = 0; i < 30 && !fs::exists(merge_file, ec); ++i) std::this_thread::sleep_for(std::chrono::seconds(2));
  const std::optional<int> merge_rc = read_status(merge_file);
  const Failed merge_failed{merge, failure(merge_rc, merge_file, merge), (logs / (merge + "_merge.out")).string()};
  if (!merge_failed.why.empty() && (!merge_rc || *merge_rc != 1 || failed_tasks.empty())) {
    report("merge job", merge_failed, 1);
    return 1;
  }
  if (!failed_tasks.empty()) {
    report("array task", failed_tasks.front(), failed_tasks.size());
    return 1;
  }
  log << fmt::format("ipbench slurm: {} tasks and the merge succeeded in {:.0f} s; outputs in {}\n", o.tasks, seconds(),
                     dir.string());
  return 0;
}

}  // namespace ipbench::commands
