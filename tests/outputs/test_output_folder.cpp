// OutputFolder and OutputFile: one output replaced as a unit, kept whole when not committed, locked against a
// second writer, repaired after a killed writer; I/O errors name the final path and errno's text.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <grp.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "api/config.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"
#include "mounts.hpp"

namespace fs = std::filesystem;
using ipbench::IoError;
using ipbench::outputs::OutputFile;
using ipbench::outputs::OutputFolder;
using ipbench::test::ScratchMount;
using ipbench::test::tree;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(IPBENCH_TEST_TMP) / name;
  ipbench::test::remove_tree(d);  // also detaches a tmpfs left by a killed run of the test
  fs::create_directories(d);
  return d;
}

void put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string get(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message of the IoError that `f` throws ("" when it throws none).
template <class F>
std::string io_error_of(F f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

// A pid that is certainly not running: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

}  // namespace

TEST(OutputFolder, CommitReplacesAFolderWithStaleEntries) {
  for (const bool exchange : {true, false}) {
    const fs::path dir = fresh(exchange ? "replace_exchange" : "replace_two_renames");
    const fs::path out = dir / "out";
    put(out / "metrics.json", "old");
    put(out / "pid" / "trace.csv", "old pid trace");  // a controller the new run does not have
    {
      OutputFolder f(out.string(), "metrics.json", exchange);
      f.write("metrics.json", "new");
      f.write("lqr/trace.csv", "new lqr trace");
      EXPECT_EQ(get(out / "metrics.json"), "old");  // nothing visible before commit
      EXPECT_TRUE(fs::exists(out / "pid" / "trace.csv"));
      f.commit();
      EXPECT_EQ(tree(dir), (std::vector<std::string>{".out.lock", "out", "out/lqr", "out/lqr/trace.csv", "out/metrics.json"}));
    }
    EXPECT_EQ(get(out / "metrics.json"), "new");
    EXPECT_EQ(get(out / "lqr" / "trace.csv"), "new lqr trace");
    // Nothing beside the folder once the writer is gone: no staging, no previous run, no lock.
    EXPECT_EQ(tree(dir), (std::vector<std::string>{"out", "out/lqr", "out/lqr/trace.csv", "out/metrics.json"}));
  }
}

TEST(OutputFolder, AFolderThatIsNotTheCommandsOutputIsNeverReplaced) {
  const fs::path dir = fresh("not_ours");
  put(dir / "home" / "notes.txt", "precious");
  try {
    OutputFolder f((dir / "home").string(), "metrics.json");
    ADD_FAILURE() << "replaced a folder without metrics.json";
  } catch (const ipbench::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "home").string() +
                                         ": the folder exists and holds no metrics.json, so it is not an ipbench "
                                         "output; outputs replace their folder as a whole: name a new or empty "
                                         "folder, or remove this one");
  }
  EXPECT_EQ(tree(dir), (std::vector<std::string>{"home", "home/notes.txt"}));
  fs::create_directories(dir / "empty");  // an empty folder is fine
  {
    OutputFolder f((dir / "empty").string(), "metrics.json");
    f.write("metrics.json", "{}");
    f.commit();
  }
  EXPECT_EQ(get(dir / "empty" / "metrics.json"), "{}");
}

TEST(OutputFolder, ANewFolderAndItsMissingParentsAreCreated) {
  const fs::path dir = fresh("new_folder");
  {
    OutputFolder f((dir / "a" / "b" / "out/").string());  // a trailing separator names the same folder
    EXPECT_EQ(f.final_path("x.txt"), (dir / "a" / "b" / "out" / "x.txt").string());
    f.write("x.txt", "x");
    f.commit();
  }
  EXPECT_EQ(get(dir / "a" / "b" / "out" / "x.txt"), "x");
  EXPECT_EQ(tree(dir / "a" / "b"), (std::vector<std::string>{"out", "out/x.txt"}));
}

TEST(OutputFolder, AnUncommittedFolderLeavesTheOldOneIntactAndNoStaging) {
  const fs::path dir = fresh("uncommitted");
  put(dir / "out" / "a.txt", "old");
  {
    OutputFolder f((dir / "out").string());
    f.write("a.txt", "new");
    f.write("b.txt", "new");
    EXPECT_TRUE(fs::exists(dir / ".out.staging"));
  }  // e.g. an exception thrown by the computing
  EXPECT_EQ(tree(dir), (std::vector<std::string>{"out", "out/a.txt"}));
  EXPECT_EQ(get(dir / "out" / "a.txt"), "old");
  {
    OutputFolder f((dir / "never").string());
    f.write("a.txt", "new");
  }
  EXPECT_FALSE(fs::exists(dir / "never"));
  EXPECT_EQ(tree(dir), (std::vector<std::string>{"out", "out/a.txt"}));
}

TEST(OutputFolder, TheLockRefusesASecondWriterWithOneLineNamingTheFolderAndTheOtherPid) {
  const fs::path dir = fresh("lock");
  const std::string out = (dir / "out").string();
  int ready[2], done[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(done), 0);
  const pid_t child = ::fork();
  if (child == 0) {  // the first writer: holds the folder until told to stop
    int rc = 0;
    try {
      OutputFolder f(out);
      char c = 1;
      (void)!::write(ready[1], &c, 1);
      (void)!::read(done[0], &c, 1);
    } catch (...) {
      rc = 1;
    }
    ::_exit(rc);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  const std::string message = io_error_of([&] { OutputFolder second(out); });
  EXPECT_NE(message.find(out + ": another ipbench (pid " + std::to_string(child) + ") is writing it"), std::string::npos)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_TRUE(fs::exists(dir / ".out.staging")) << "the refused writer must not touch the first one's staging";
  (void)!::write(done[1], &c, 1);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  // Released: the next writer gets it, and an OutputFile is locked the same way.
  EXPECT_NO_THROW(OutputFolder again(out));
  OutputFile file((dir / "f.json").string());
  EXPECT_NE(io_error_of([&] { OutputFile second((dir / "f.json").string()); })
                .find("f.json: another writer in this ipbench (pid " + std::to_string(::getpid()) + ") is writing it"),
            std::string::npos);
}

TEST(OutputFolder, AKilledWritersForkedWorkersDoNotKeepItsLock) {
  const fs::path dir = fresh("lock_workers");
  const std::string out = (dir / "out").string();
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t writer = ::fork();
  if (writer == 0) {  // a writer with a worker process forked while it holds the folder, as process isolation does
    OutputFolder f(out);
    const pid_t worker = ::fork();
    if (worker == 0) {
      ::sleep(30);
      ::_exit(0);
    }
    (void)!::write(ready[1], &worker, sizeof worker);
    ::pause();
    ::_exit(0);
  }
  pid_t worker = 0;
  ASSERT_EQ(::read(ready[0], &worker, sizeof worker), static_cast<ssize_t>(sizeof worker));
  EXPECT_NE(io_error_of([&] { OutputFolder second(out); }).find("(pid " + std::to_string(writer) + ")"), std::string::npos);
  ::kill(writer, SIGKILL);
  int status = 0;
  ::waitpid(writer, &status, 0);
  EXPECT_EQ(::kill(worker, 0), 0) << "the worker is still alive";
  EXPECT_NO_THROW({
    OutputFolder next(out);
    next.write("a.txt", "next");
    next.commit();
  });
  ::kill(worker, SIGKILL);
  EXPECT_EQ(get(dir / "out" / "a.txt"), "next");
}

TEST(OutputFolder, StaleStagingOfADeadPidIsCleanedAndResumeFilesAreKept) {
  const fs::path dir = fresh("stale");
  put(dir / "out" / "a.txt", "old");
  put(dir / ".out.staging" / "half" / "written.csv", "junk of a killed writer");
  put(dir / ".out.lock", std::to_string(dead_pid()) + "\n");
  put(dir / ".out.resume.jsonl", "{\"item\": 1}\n");  // the caller's journal beside the folder
  {
    OutputFolder f((dir / "out").string());
    EXPECT_EQ(f.sibling(".resume.jsonl"), (dir / ".out.resume.jsonl").string());
    EXPECT_TRUE(fs::is_empty(dir / ".out.staging"));
    f.write("b.txt", "new");
    f.commit();
  }
  EXPECT_EQ(tree(dir), (std::vector<std::string>{".out.resume.jsonl", "out", "out/b.txt"}));
  EXPECT_EQ(get(dir / ".out.resume.jsonl"), "{\"item\": 1}\n");
}

TEST(OutputFolder, AKillBetweenTheTwoRenamesOfTheFallbackBringsThePreviousRunBack) {
  const fs::path dir = fresh("two_renames_cut");
  // The state after "final -> .old" and before ".staging -> final".
  put(dir / ".out.old" / "a.txt", "previous");
  put(dir / ".out.staging" / "a.txt", "next");
  {
    OutputFolder f((dir / "out").string(), "", false);
    EXPECT_EQ(get(dir / "out" / "a.txt"), "previous");
  }
  EXPECT_EQ(tree(dir), (std::vector<std::string>{"out", "out/a.txt"}));
  // A kill after both renames: the previous run under .old is removed, the new folder stays.
  put(dir / ".out.old" / "a.txt", "previous");
  { OutputFolder f((dir / "out").string(), "", false); }
  EXPECT_EQ(tree(dir), (std::vector<std::string>{"out", "out/a.txt"}));
  EXPECT_EQ(get(dir / "out" / "a.txt"), "previous");
}

TEST(OutputFolder, PathsStayInsideTheFolder) {
  const fs::path dir = fresh("inside");
  OutputFolder f((dir / "out").string());
  EXPECT_THROW(f.path("../escape.txt"), std::logic_error);
  EXPECT_THROW(f.path("/etc/passwd"), std::logic_error);
  EXPECT_EQ(f.path("sub/x.txt"), (dir / ".out.staging" / "sub" / "x.txt").string());
  EXPECT_TRUE(fs::is_directory(dir / ".out.staging" / "sub"));
}

TEST(OutputFolder, AFileWhereTheFolderShouldBeIsAnIoError) {
  const fs::path dir = fresh("not_a_folder");
  put(dir / "out", "a file");
  const std::string message = io_error_of([&] { OutputFolder f((dir / "out").string()); });
  EXPECT_NE(message.find((dir / "out").string() + ": cannot replace it with a folder: Not a directory"),
            std::string::npos)
      << message;
  EXPECT_EQ(tree(dir), (std::vector<std::string>{"out"}));
}

TEST(OutputFolder, AReadOnlyFolderIsRefusedAtConstructionNamingThePathAndErrno) {
  const fs::path dir = fresh("read_only");
  ScratchMount ro(dir / "ro", "64k", true);
  if (!ro.error().empty()) GTEST_SKIP() << ro.error();
  const std::string out = (dir / "ro" / "out").string();
  const std::string message = io_error_of([&] { OutputFolder f(out); });
  EXPECT_NE(message.find(out + ": "), std::string::npos) << message;
  EXPECT_NE(message.find("Read-only file system"), std::string::npos) << message;
  const std::string deeper = (dir / "ro" / "a" / "out").string();
  EXPECT_NE(io_error_of([&] { OutputFolder f(deeper); }).find(deeper + ": cannot create the folder"), std::string::npos);
  EXPECT_NE(io_error_of([&] { OutputFile f((dir / "ro" / "v.mp4").string()); }).find("Read-only file system"),
            std::string::npos);
  // The mount point itself cannot be swapped: said before any computing, not at commit.
  EXPECT_NE(io_error_of([&] { OutputFolder f((dir / "ro").string()); }).find("a mount point cannot be replaced"),
            std::string::npos);
}

TEST(OutputFolder, AFullDiskIsAnIoErrorNamingTheFinalFileAndLeavesNothingBehind) {
  const fs::path dir = fresh("full");
  ScratchMount tiny(dir / "tiny", "64k");
  if (!tiny.error().empty()) GTEST_SKIP() << tiny.error();
  put(dir / "tiny" / "out" / "a.txt", "previous run");
  const std::string big(200 * 1024, 'x');
  {
    OutputFolder f((dir / "tiny" / "out").string());
    const std::string message = io_error_of([&] { f.write("sub/big.csv", big); });
    EXPECT_EQ(message, (dir / "tiny" / "out" / "sub" / "big.csv").string() + ": cannot write: No space left on device");
  }
  EXPECT_EQ(tree(dir / "tiny"), (std::vector<std::string>{"out", "out/a.txt"}));
  EXPECT_EQ(get(dir / "tiny" / "out" / "a.txt"), "previous run");
  // A single file: OutputFile and write_file_atomic say the same, and remove their temporary files.
  {
    OutputFile f((dir / "tiny" / "v.json").string());
    EXPECT_EQ(io_error_of([&] { f.write(big); }),
              (dir / "tiny" / "v.json").string() + ": cannot write: No space left on device");
  }
  EXPECT_EQ(io_error_of([&] { ipbench::outputs::write_file_atomic((dir / "tiny" / "w.json").string(), big); }),
            (dir / "tiny" / "w.json").string() + ": cannot write: No space left on device");
  EXPECT_EQ(tree(dir / "tiny"), (std::vector<std::string>{"out", "out/a.txt"}));
  // Completely full: refused at construction (the pid of the lock does not fit), before any computing.
  std::ofstream(dir / "tiny" / "fill", std::ios::binary) << std::string(100 * 1024, 'f');
  const std::string message = io_error_of([&] { OutputFolder f((dir / "tiny" / "out").string()); });
  EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
  EXPECT_EQ(tree(dir / "tiny"), (std::vector<std::string>{"fill", "out", "out/a.txt"}));
}

TEST(OutputFile, CommitRenamesIntoPlaceAndStaleTemporaryFilesOfDeadWritersAreRemoved) {
  const fs::path dir = fresh("output_file");
  put(dir / "v.mp4", "old video");
  const std::string stale = ".v.partial-" + std::to_string(dead_pid()) + ".mp4";
  put(dir / stale, "half a video");
  put(dir / ".v.partial-1.json", "another file's");  // not ours: another extension
  {
    OutputFile f((dir / "v.mp4").string());
    EXPECT_EQ(fs::path(f.temp_path()).parent_path(), dir);
    EXPECT_EQ(fs::path(f.temp_path()).extension(), ".mp4");  // encoders pick the container from it
    EXPECT_FALSE(fs::exists(dir / stale));
    f.write("new video");
    EXPECT_EQ(get(dir / "v.mp4"), "old video");
    f.commit();
  }
  EXPECT_EQ(get(dir / "v.mp4"), "new video");
  EXPECT_EQ(tree(dir), (std::vector<std::string>{".v.partial-1.json", "v.mp4"}));
  {
    OutputFile f((dir / "v.mp4").string());
    f.write("never committed");
  }
  EXPECT_EQ(get(dir / "v.mp4"), "new video");
  EXPECT_EQ(tree(dir), (std::vector<std::string>{".v.partial-1.json", "v.mp4"}));
}

namespace {

// What `body` throws when run by the unprivileged user nobody (uid/gid 65534) in a forked child: "" for nothing,
// else the IoError's message ("!" + what() for any other exception). Needs root to switch users.
std::string as_nobody(const std::function<void()>& body) {
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    std::string message;
    if (::setgroups(0, nullptr) != 0 || ::setresgid(65534, 65534, 65534) != 0 || ::setresuid(65534, 65534, 65534) != 0) {
      message = "!cannot become nobody";
    } else {
      try {
        body();
      } catch (const IoError& e) {
        message = e.what();
      } catch (const std::exception& e) {
        message = std::string("!") + e.what();
      }
    }
    (void)!::write(fds[1], message.data(), message.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string message;
  char buffer[4096];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return message;
}

// A scratch folder nobody can reach (the build tree may sit below folders it cannot enter), made by root.
fs::path shared_scratch(const std::string& name, fs::perms mode) {
  const fs::path d = fs::temp_directory_path() / ("ipbench-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  fs::permissions(d, mode);
  return d;
}

// A previous `run` output owned by root, with a subfolder (a controller's traces) and default modes 0755/0644.
void root_owned_output(const fs::path& out) {
  fs::create_directories(out / "lqr");
  std::ofstream(out / "metrics.json") << "{}";
  std::ofstream(out / "lqr" / "trace.csv") << "t\n";
  fs::permissions(out, fs::perms(0755));
  fs::permissions(out / "lqr", fs::perms(0755));
}

}  // namespace

// Another user's previous output is refused when the folder is constructed (before any computing), naming the
// owner and the reason, and left as it was: in a writable parent (its folders are not ours to empty) and in a
// sticky one (only the owner may rename it). Before, the sticky case failed only at commit, and the writable one
// swapped the old run into a hidden staging folder it could not remove, which blocked every later run.
TEST(OutputFolder, AnotherUsersPreviousOutputIsRefusedBeforeComputingWithTheRealReason) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to make files of another user";
  const fs::perms all = fs::perms::all, sticky = fs::perms::all | fs::perms::sticky_bit;

  const fs::path writable = shared_scratch("writable-parent", all);
  root_owned_output(writable / "out");
  const auto before = tree(writable / "out");
  std::string m = as_nobody([&] { OutputFolder f((writable / "out").string(), "metrics.json"); });
  EXPECT_NE(m.find((writable / "out").string() + ": cannot replace the previous output: it belongs to root (uid 0)"),
            std::string::npos) << m;
  EXPECT_NE(m.find("nobody (uid 65534), cannot remove what it holds"), std::string::npos) << m;
  EXPECT_EQ(tree(writable / "out"), before);
  EXPECT_FALSE(fs::exists(writable / ".out.staging"));
  // A folder writable by all but a subfolder that is not: the subfolder is named.
  fs::permissions(writable / "out", all);
  m = as_nobody([&] { OutputFolder f((writable / "out").string(), "metrics.json"); });
  EXPECT_NE(m.find("out/lqr belongs to root (uid 0) (mode 0755)"), std::string::npos) << m;
  // Made the other user's to remove: accepted, committed, and the previous run is gone.
  fs::permissions(writable / "out" / "lqr", all);
  m = as_nobody([&] {
    OutputFolder f((writable / "out").string(), "metrics.json");
    f.write("metrics.json", "{\"new\": 1}");
    f.commit();
  });
  EXPECT_EQ(m, "");
  EXPECT_FALSE(fs::exists(writable / "out" / "lqr"));

  const fs::path tmp = shared_scratch("sticky-parent", sticky);
  root_owned_output(tmp / "out");
  fs::permissions(tmp / "out", all);
  fs::permissions(tmp / "out" / "lqr", all);
  m = as_nobody([&] { OutputFolder f((tmp / "out").string(), "metrics.json"); });
  EXPECT_NE(m.find("cannot replace the previous output: it belongs to root (uid 0) and"), std::string::npos) << m;
  EXPECT_NE(m.find("is sticky"), std::string::npos) << m;
  EXPECT_TRUE(fs::exists(tmp / "out" / "lqr" / "trace.csv"));
  EXPECT_FALSE(fs::exists(tmp / ".out.staging"));
  // The same for a single output file (a video, a shard file).
  std::ofstream(tmp / "v.mp4") << "old";
  m = as_nobody([&] { OutputFile f((tmp / "v.mp4").string()); });
  EXPECT_NE(m.find("cannot replace the previous file: it belongs to root (uid 0)"), std::string::npos) << m;

  // What an interrupted writer of another user left is named as such.
  const fs::path left = shared_scratch("leftover", all);
  root_owned_output(left / ".out.staging");
  m = as_nobody([&] { OutputFolder f((left / "out").string(), "metrics.json"); });
  EXPECT_NE(m.find("cannot replace what an interrupted writer left (.out.staging): it belongs to root"),
            std::string::npos) << m;
  for (const auto& d : {writable, tmp, left}) fs::remove_all(d);
}
