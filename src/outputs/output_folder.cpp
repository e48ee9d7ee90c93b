#include "outputs/output_folder.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "api/config.hpp"

namespace ipbench::outputs {
namespace fs = std::filesystem;

namespace {

// The folder as the user named it, without trailing separators ("out/" -> "out").
std::string shown_name(const std::string& path) {
  fs::path p(path);
  while (!p.empty() && !p.has_filename() && p != p.root_path()) p = p.parent_path();
  return p.string();
}

// Absolute and normal; a symlinked folder is replaced where it points, so the link stays a link.
std::string absolute_name(const std::string& shown) {
  if (shown.empty()) throw IoError("(empty path): not an output name");
  fs::path p = fs::absolute(shown).lexically_normal();
  while (!p.has_filename() && p != p.root_path()) p = p.parent_path();
  std::error_code ec;
  if (fs::is_symlink(p, ec)) {
    const fs::path target = fs::canonical(p, ec);
    if (!ec) p = target;
  }
  if (!p.has_filename() || p == p.root_path()) throw IoError(shown + ": cannot be replaced as a unit (name a folder below it)");
  return p.string();
}

// Creates the parent folders of `final_path` and returns the parent.
std::string make_parent(const std::string& final_path, const std::string& shown) {
  const fs::path parent = fs::path(final_path).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) {
    const fs::path shown_parent = fs::path(shown).parent_path();
    throw io_error(shown, "cannot create the folder " + (shown_parent.empty() ? parent : shown_parent).string(),
                   ec.value());
  }
  return parent.string();
}

// "alice (uid 1000)", or "uid 1000" for a uid without a passwd entry.
std::string user_name(uid_t uid) {
  passwd entry{}, *found = nullptr;
  char buffer[1024];
  if (::getpwuid_r(uid, &entry, buffer, sizeof buffer, &found) == 0 && found)
    return std::string(found->pw_name) + " (uid " + std::to_string(uid) + ")";
  return "uid " + std::to_string(uid);
}

// Why this process could not remove or rename `entry` of folder `parent` (stat results given), or "" when it
// can: the sticky bit lets only the entry's owner, the folder's owner or a privileged user do it (unlink(2)).
std::string sticky_refusal(const struct stat& entry, const struct stat& parent, const std::string& parent_shown) {
  const uid_t me = ::geteuid();
  if (!(parent.st_mode & S_ISVTX) || me == 0 || me == entry.st_uid || me == parent.st_uid) return "";
  return "it belongs to " + user_name(entry.st_uid) + " and " + parent_shown +
         " is sticky (only its owner or the entry's may remove or rename it)";
}

// The reason this process cannot replace the existing output `path` (a folder it would remove whole, or a file it
// would rename over), or "" when it can. Checked before any computing, so a run that could never commit is refused
// at once with the real reason instead of after its work (a sticky parent) or leaving the previous run behind as a
// hidden staging folder it cannot remove (a writable parent, another user's folders inside).
std::string replace_refusal(const std::string& path, const std::string& shown) {
  struct stat st{}, parent_st{};
  if (::lstat(path.c_str(), &st) != 0) return "";
  const fs::path parent = fs::path(path).parent_path();
  const fs::path shown_parent = fs::path(shown).parent_path();
  const std::string parent_shown = shown_parent.empty() ? std::string(".") : shown_parent.string();
  if (::stat(parent.c_str(), &parent_st) == 0) {
    const std::string sticky = sticky_refusal(st, parent_st, parent_shown);
    if (!sticky.empty()) return sticky;
  }
  if (!S_ISDIR(st.st_mode)) return "";
  // Removing a folder whole needs write and search permission in it and in every folder below it.
  std::vector<fs::path> folders{path};
  while (!folders.empty()) {
    const fs::path d = folders.back();
    folders.pop_back();
    struct stat ds{};
    if (::lstat(d.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode)) continue;
    const std::string d_shown = (fs::path(shown) / fs::relative(d, path)).lexically_normal().string();
    if (::faccessat(AT_FDCWD, d.c_str(), W_OK | X_OK, AT_EACCESS) != 0) {
      const std::string which = d == fs::path(path) ? std::string("it") : d_shown;
      char mode[16];
      std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(ds.st_mode & 07777));
      if (ds.st_uid == ::geteuid()) return which + " is not writable (mode " + mode + "), so what it holds cannot be removed";
      return which + " belongs to " + user_name(ds.st_uid) + " (mode " + mode + ") and this user, " +
             user_name(::geteuid()) + ", cannot remove what it holds";
    }
    std::error_code ec;
    for (auto it = fs::directory_iterator(d, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
      struct stat es{};
      if (::lstat(it->path().c_str(), &es) != 0) continue;
      const std::string sticky = sticky_refusal(es, ds, d_shown);
      if (!sticky.empty()) return (fs::path(d_shown) / it->path().filename()).string() + ": " + sticky;
      if (S_ISDIR(es.st_mode)) folders.push_back(it->path());
    }
  }
  return "";
}

void check_replaceable(const std::string& path, const std::string& shown, const std::string& what) {
  const std::string why = replace_refusal(path, shown);
  if (!why.empty())
    throw IoError(shown + ": cannot replace " + what + ": " + why + "; remove it as its owner or name another output");
}

std::string dot_name(const std::string& parent, const std::string& name, const std::string& suffix) {
  return (fs::path(parent) / ("." + name + suffix)).string();
}

// fsync of a file or folder; 0 or the errno.
int sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return errno;
  const int rc = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return rc;
}

bool exists_no_follow(const std::string& path) {
  struct stat st{};
  return ::lstat(path.c_str(), &st) == 0;
}

// Lock files this process holds: POSIX locks do not conflict within a process (and closing any descriptor of
// the file would drop them), so a second writer in the same process is refused here.
std::mutex held_mutex;
std::set<std::string> held_files;

// The pid holding the lock on `fd`'s file, from the kernel, else from the pid line the holder wrote ("unknown"
// while it has not yet).
std::string holder_pid(int fd, const std::string& file) {
  struct flock query{};
  query.l_type = F_WRLCK;
  query.l_whence = SEEK_SET;
  if (::fcntl(fd, F_GETLK, &query) == 0 && query.l_type != F_UNLCK && query.l_pid > 0) return std::to_string(query.l_pid);
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      ::close(fd);
      std::string s(buf, n > 0 ? static_cast<size_t>(n) : 0);
      while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
      if (!s.empty()) return s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return "unknown";
}

}  // namespace

IoError io_error(const std::string& shown, const std::string& what, int error_number) {
  return IoError(shown + ": " + what + ": " + std::strerror(error_number));
}

void write_whole_file(const std::string& file, const std::string& content, const std::string& shown, bool sync) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw io_error(shown, "cannot write", errno);
  const char* p = content.data();
  size_t left = content.size();
  int error = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  // Delayed allocation (ext4, XFS) reports a full disk only here, not at write().
  if (!error && sync && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && !error) error = errno;
  if (error) {
    ::unlink(file.c_str());
    throw io_error(shown, "cannot write", error);
  }
}

OutputLock::OutputLock(const std::string& lock_file, const std::string& shown)
    : file_(lock_file), owner_pid_(::getpid()) {
  const std::string busy = "is writing it; wait for that one to finish or choose another output";
  {
    const std::lock_guard<std::mutex> guard(held_mutex);
    if (!held_files.insert(file_).second)
      throw IoError(shown + ": another writer in this ipbench (pid " + std::to_string(owner_pid_) + ") " + busy);
  }
  try {
    acquire(shown, busy);
  } catch (...) {
    const std::lock_guard<std::mutex> guard(held_mutex);
    held_files.erase(file_);
    throw;
  }
}

void OutputLock::acquire(const std::string& shown, const std::string& busy) {
  const std::string parent = fs::path(shown).parent_path().empty() ? "." : fs::path(shown).parent_path().string();
  // A POSIX record lock (fcntl), not flock: it belongs to this process alone, so worker processes forked while
  // it is held (process isolation) neither hold it nor keep it after this process is killed.
  struct flock whole{};
  whole.l_type = F_WRLCK;
  whole.l_whence = SEEK_SET;
  for (int attempt = 0;; ++attempt) {
    const int fd = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) throw io_error(shown, "cannot write in " + parent, errno);
    if (::fcntl(fd, F_SETLK, &whole) != 0) {
      const int e = errno;
      if (e != EACCES && e != EAGAIN) {
        ::close(fd);
        throw io_error(shown, "cannot lock " + file_, e);
      }
      const std::string pid = holder_pid(fd, file_);
      ::close(fd);
      throw IoError(shown + ": another ipbench (pid " + pid + ") " + busy);
    }
    // A releasing holder unlinks the file before it closes it: when ours is no longer the file at that name,
    // the lock we got guards nothing, so take it again on the file now there.
    struct stat held{}, named{};
    if (::fstat(fd, &held) == 0 && ::stat(file_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      fd_ = fd;
      break;
    }
    ::close(fd);
    if (attempt > 100) throw IoError(shown + ": cannot lock " + file_ + ": it keeps being replaced");
  }
  const std::string pid = std::to_string(owner_pid_) + "\n";
  int error = 0;
  if (::ftruncate(fd_, 0) != 0)
    error = errno;
  else if (::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
    error = errno ? errno : EIO;
  if (error) {  // a disk too full for a pid is too full for the outputs: say so before any computing
    ::unlink(file_.c_str());
    ::close(fd_);
    fd_ = -1;
    throw io_error(shown, "cannot write in " + parent, error);
  }
}

OutputLock::~OutputLock() {
  if (::getpid() != owner_pid_) return;  // a forked child holds no part of its parent's lock
  if (fd_ >= 0) {
    ::unlink(file_.c_str());  // while still held: see the inode check in acquire()
    ::close(fd_);
  }
  const std::lock_guard<std::mutex> guard(held_mutex);
  held_files.erase(file_);
}

OutputFolder::OutputFolder(const std::string& dir, const std::string& marker, bool use_exchange)
    : shown_(shown_name(dir)),
      final_(absolute_name(shown_)),
      parent_(make_parent(final_, shown_)),
      name_(fs::path(final_).filename().string()),
      staging_(dot_name(parent_, name_, ".staging")),
      old_(dot_name(parent_, name_, ".old")),
      use_exchange_(use_exchange),
      owner_pid_(::getpid()),
      lock_(dot_name(parent_, name_, ".lock"), shown_) {
  struct stat st{}, parent_st{};
  if (::stat(final_.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) throw io_error(shown_, "cannot replace it with a folder", ENOTDIR);
    if (::stat(parent_.c_str(), &parent_st) == 0 && parent_st.st_dev != st.st_dev)
      throw IoError(shown_ + ": a mount point cannot be replaced as a unit; name a folder inside it");
    // The whole folder is replaced: one that is not this command's output (a home folder, a source tree) is not.
    std::error_code ec;
    if (!marker.empty() && !fs::is_empty(final_, ec) && !exists_no_follow((fs::path(final_) / marker).string()))
      throw ConfigError(shown_ + ": the folder exists and holds no " + marker +
                        ", so it is not an ipbench output; outputs replace their folder as a whole: name a new or "
                        "empty folder, or remove this one");
  }
  // The previous output and what a killed writer left must be ours to remove, or the commit could never finish.
  check_replaceable(final_, shown_, "the previous output");
  check_replaceable(staging_, shown_, "what an interrupted writer left (" + fs::path(staging_).filename().string() + ")");
  check_replaceable(old_, shown_, "the previous run's leftovers (" + fs::path(old_).filename().string() + ")");
  recover();
  if (::mkdir(staging_.c_str(), 0777) != 0) {
    const fs::path shown_parent = fs::path(shown_).parent_path();
    throw io_error(shown_, "cannot create a folder in " + (shown_parent.empty() ? "." : shown_parent.string()), errno);
  }
}

// What a killed writer may have left, repaired under the lock: a staging folder (never committed, or the
// previous run after an exchange), and the previous run under .old when a two-rename swap was cut between
// its renames (it comes back: the folder holds the previous run, whole).
void OutputFolder::recover() {
  std::error_code ec;
  if (exists_no_follow(old_)) {
    if (!exists_no_follow(final_)) {
      if (::rename(old_.c_str(), final_.c_str()) != 0) throw io_error(shown_, "cannot restore the previous run", errno);
    } else {
      fs::remove_all(old_, ec);
      if (ec) throw io_error(shown_, "cannot remove the previous run's leftovers", ec.value());
    }
  }
  if (exists_no_follow(staging_)) {
    fs::remove_all(staging_, ec);
    if (ec) throw io_error(shown_, "cannot remove what an interrupted writer left", ec.value());
  }
}

OutputFolder::~OutputFolder() {
  if (committed_ || ::getpid() != owner_pid_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // the next writer removes what is left, under the lock
}

std::string OutputFolder::path(const std::string& relative) const {
  const fs::path rel = fs::path(relative).lexically_normal();
  if (rel.empty() || rel.is_absolute() || *rel.begin() == "..")
    throw std::logic_error("OutputFolder: '" + relative + "' is not a path inside the folder");
  const fs::path p = fs::path(staging_) / rel;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw io_error(final_path(rel.parent_path().string()), "cannot create the folder", ec.value());
  return p.string();
}

std::string OutputFolder::final_path(const std::string& relative) const {
  return relative.empty() ? shown_ : (fs::path(shown_) / relative).string();
}

void OutputFolder::write(const std::string& relative, const std::string& content) const {
  // Not fsynced one by one: commit() syncs the whole staging folder before the swap.
  write_whole_file(path(relative), content, final_path(relative), false);
}

std::string OutputFolder::sibling(const std::string& suffix) const { return dot_name(parent_, name_, suffix); }

void OutputFolder::commit() {
  if (committed_) throw std::logic_error("OutputFolder: " + shown_ + " committed twice");
  // Every staged byte on disk before the swap: after a crash the folder holds whole files of one run.
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(staging_, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const bool dir = it->is_directory(ec);
    if (!dir && !it->is_regular_file(ec)) continue;
    if (const int e = sync_path(it->path().string(), dir))
      throw io_error(final_path(fs::relative(it->path(), staging_).string()), "cannot write", e);
  }
  if (ec) throw io_error(shown_, "cannot read back the staged files", ec.value());
  if (const int e = sync_path(staging_, true)) throw io_error(shown_, "cannot write", e);
  swap_into_place();
  committed_ = true;
  sync_path(parent_, true);  // the rename itself on disk; the folder is in place either way
}

void OutputFolder::swap_into_place() {
  if (!exists_no_follow(final_)) {
    if (::rename(staging_.c_str(), final_.c_str()) != 0) throw io_error(shown_, "cannot move into place", errno);
    return;
  }
  if (use_exchange_) {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
      // The previous run is now under the staging name; a failure here leaves it for the next writer to remove.
      std::error_code ec;
      fs::remove_all(staging_, ec);
      return;
    }
    if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP)
      throw io_error(shown_, "cannot move into place", errno);
  }
  // No RENAME_EXCHANGE here: two renames. A kill between them leaves no final folder and the previous run
  // under .old, which recover() puts back.
  if (::rename(final_.c_str(), old_.c_str()) != 0) throw io_error(shown_, "cannot move the previous run aside", errno);
  if (::rename(staging_.c_str(), final_.c_str()) != 0) {
    const int e = errno;
    ::rename(old_.c_str(), final_.c_str());
    throw io_error(shown_, "cannot move into place", e);
  }
  std::error_code ec;
  fs::remove_all(old_, ec);
}

namespace {

// ".<stem>.partial-" (appended, not "." + ...: GCC 12 warns falsely on that concatenation, -Wrestrict).
std::string partial_prefix(const fs::path& p) {
  std::string prefix(1, '.');
  prefix += p.stem().string();
  prefix += ".partial-";
  return prefix;
}

std::string temp_beside(const std::string& final_path) {
  const fs::path p(final_path);
  return (p.parent_path() / (partial_prefix(p) + std::to_string(::getpid()) + p.extension().string())).string();
}

// Removes ".<stem>.partial-<digits><ext>" files that killed writers of `final_path` left.
void remove_stale_partials(const std::string& final_path) {
  const fs::path p(final_path);
  const std::string prefix = partial_prefix(p), ext = p.extension().string();
  std::error_code ec;
  for (auto it = fs::directory_iterator(p.parent_path(), ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.size() <= prefix.size() + ext.size() || n.compare(0, prefix.size(), prefix) != 0 ||
        n.compare(n.size() - ext.size(), ext.size(), ext) != 0)
      continue;
    const std::string pid = n.substr(prefix.size(), n.size() - prefix.size() - ext.size());
    if (pid.find_first_not_of("0123456789") == std::string::npos) {
      std::error_code rm;
      fs::remove(it->path(), rm);
    }
  }
}

std::string absolute_file(const std::string& shown) {
  if (shown.empty()) throw IoError("(empty path): not an output name");
  const fs::path p = fs::absolute(shown).lexically_normal();
  if (!p.has_filename()) throw IoError(shown + ": not a file name");
  return p.string();
}

}  // namespace

OutputFile::OutputFile(const std::string& path)
    : shown_(path),
      final_(absolute_file(path)),
      parent_(make_parent(final_, shown_)),
      temp_(temp_beside(final_)),
      owner_pid_(::getpid()),
      lock_(dot_name(parent_, fs::path(final_).filename().string(), ".lock"), shown_) {
  struct stat st{};
  if (::stat(final_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw io_error(shown_, "cannot replace it with a file", EISDIR);
  check_replaceable(final_, shown_, "the previous file");
  remove_stale_partials(final_);
  // Created now, so a folder we cannot write to fails before any computing.
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    const fs::path shown_parent = fs::path(shown_).parent_path();
    throw io_error(shown_, "cannot write in " + (shown_parent.empty() ? "." : shown_parent.string()), errno);
  }
  ::close(fd);
}

OutputFile::~OutputFile() {
  if (!committed_ && ::getpid() == owner_pid_) ::unlink(temp_.c_str());
}

void OutputFile::write(const std::string& content) const { write_whole_file(temp_, content, shown_, false); }

void OutputFile::commit() {
  if (committed_) throw std::logic_error("OutputFile: " + shown_ + " committed twice");
  if (const int e = sync_path(temp_, false)) throw io_error(shown_, "cannot write", e);
  if (::rename(temp_.c_str(), final_.c_str()) != 0) throw io_error(shown_, "cannot move into place", errno);
  committed_ = true;
  sync_path(parent_, true);
}

}  // namespace ipbench::outputs
