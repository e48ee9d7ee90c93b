#pragma once
// Outputs written as a unit: a folder (OutputFolder) or a single file (OutputFile) is checked, locked and staged
// before any computing, filled in a private staging place and swapped into place by commit(), so a reader, a
// kill or a full disk never leaves a mix of two runs or a half-written file under the final name.
// docs/outputs.md describes the protocol.
#include <stdexcept>
#include <string>

namespace ipbench {

/// An output could not be written: the message names the final path (never a staging or temporary name) and
/// the system's reason (strerror). The command line maps it to exit code 3.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ipbench

namespace ipbench::outputs {

/// "<shown>: <what>: <strerror(error_number)>" as an IoError.
IoError io_error(const std::string& shown, const std::string& what, int error_number);

/// Writes content to `file` (created or truncated, mode 0666 less the umask), fsyncs it when `sync`; on failure
/// removes it and throws IoError naming `shown` (the path the user will look for) and errno's text.
void write_whole_file(const std::string& file, const std::string& content, const std::string& shown, bool sync = true);

/// An exclusive lock on "<parent>/.<name>.lock" (a POSIX record lock, the holder's pid written in it), held for
/// the lifetime of the object by this process only (not by children it forks); the file is removed on release.
/// A second holder, in another process or this one, fails at once.
class OutputLock {
 public:
  /// `lock_file` is the lock's path; `shown` names the guarded output in the refusal. Throws IoError.
  OutputLock(const std::string& lock_file, const std::string& shown);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  void acquire(const std::string& shown, const std::string& busy);

  std::string file_;
  int fd_ = -1;
  long owner_pid_ = 0;
};

/// One output folder written as a unit. The constructor (call it before computing) creates missing parents,
/// locks "<parent>/.<name>.lock", repairs what a killed writer left (stale staging, an interrupted swap) and
/// creates the staging folder "<parent>/.<name>.staging"; files go there, and commit() swaps it with the final
/// folder (renameat2 RENAME_EXCHANGE, two renames where the filesystem lacks it). Without commit() the
/// destructor removes the staging and the final folder stays as it was. Files named "<parent>/.<name>.resume*"
/// belong to the caller (sibling()) and are never touched.
class OutputFolder {
 public:
  /// `dir` is the final folder. `marker` is a file every whole output of the command holds (run: metrics.json):
  /// an existing non-empty folder without it is refused (ConfigError), so an --out naming some other folder is
  /// never replaced; "" replaces any folder. `use_exchange` false takes the two-rename path (filesystems without
  /// RENAME_EXCHANGE; tests). Throws IoError when the folder cannot be written or another writer holds it.
  explicit OutputFolder(const std::string& dir, const std::string& marker = "", bool use_exchange = true);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Where `relative` is written before commit (inside the staging folder); creates its parent folders.
  std::string path(const std::string& relative) const;
  /// Where `relative` will be after commit, as the user named the folder: for messages.
  std::string final_path(const std::string& relative = "") const;
  /// Writes `relative` into the staging folder; IoError names its final path.
  void write(const std::string& relative, const std::string& content) const;
  /// "<parent>/.<name><suffix>": a file the caller keeps beside the folder under the same lock (a resume journal).
  std::string sibling(const std::string& suffix) const;
  /// Flushes every staged file to disk and swaps the staging folder into place; the previous folder is removed.
  void commit();

 private:
  void recover();
  void swap_into_place();

  std::string shown_;    ///< the folder as the user named it
  std::string final_;    ///< absolute
  std::string parent_, name_, staging_, old_;
  bool use_exchange_ = true;
  bool committed_ = false;
  long owner_pid_ = 0;   ///< a forked child that inherits this object must not clean up its parent's staging
  OutputLock lock_;
};

/// One output file written as a unit: locked ("<parent>/.<name>.lock"), written to a temporary name beside it
/// (".<stem>.partial-<pid><ext>", the extension kept for writers that pick a format from it) that the
/// constructor creates, so an unwritable folder fails before any computing, and renamed into place by commit().
class OutputFile {
 public:
  /// Throws IoError when the file cannot be written or another writer holds it.
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// The temporary file to write (for writers that open files themselves, e.g. a video encoder).
  const std::string& temp_path() const { return temp_; }
  /// The final path, for messages.
  const std::string& final_path() const { return shown_; }
  /// Writes the whole content to the temporary file; IoError names the final path.
  void write(const std::string& content) const;
  /// Flushes the temporary file to disk and renames it to the final path.
  void commit();

 private:
  std::string shown_, final_, parent_, temp_;  ///< final_ and parent_ absolute
  bool committed_ = false;
  long owner_pid_ = 0;
  OutputLock lock_;
};

}  // namespace ipbench::outputs
