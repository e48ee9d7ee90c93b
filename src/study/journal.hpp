#pragma once
// A resume journal: the finished work items of a command, appended one JSON line each and flushed as they finish,
// so that `--resume` after a kill or Ctrl-C runs only the others. Its first line names the run it belongs to; a
// journal of another run is refused. table4 and sweep keep one each.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

namespace ipbench::study {

/// Where two run keys (or study identities) first differ, as "PATH differs: A against B" (values cut to a short
/// line); "" when they are equal. Merge and --resume name it when they refuse.
std::string key_difference(const nlohmann::json& a, const nlohmann::json& b);

class Journal {
 public:
  /// Opens (and, with resume, reads) the journal at path. `kind` names the command in the header and messages
  /// ("table4", "sweep"); `run_key` is everything that decides the items' results. Throws ConfigError when resume
  /// finds another run's journal, IoError when it cannot be written.
  Journal(std::filesystem::path path, const std::string& kind, const nlohmann::json& run_key, bool resume);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// What the constructor with resume refuses, checked without opening the journal for writing: ConfigError when
  /// `path` holds the journal of another run (a missing journal is fine: everything runs).
  static void check(const std::filesystem::path& path, const std::string& kind, const nlohmann::json& run_key);

  /// The records read back by resume, by item id.
  const std::map<std::string, nlohmann::json>& loaded() const { return loaded_; }
  /// Appends one finished item and flushes it. Throws IoError.
  void append(const std::string& id, const nlohmann::json& record);
  /// Deletes the journal (the run finished and wrote its outputs).
  void remove();

 private:
  std::filesystem::path path_;
  std::map<std::string, nlohmann::json> loaded_;
  std::FILE* file_ = nullptr;
};

}  // namespace ipbench::study
