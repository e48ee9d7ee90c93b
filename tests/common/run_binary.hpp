// Helpers for the tests that drive the real ipbench binary: run a shell command, capture its output and exit code.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace ipbench::test {

/// What a command printed (stdout and stderr together) and its exit code (-1 if it did not exit normally).
struct CommandResult {
  int code;
  std::string out;
};

/// Runs `command` through the shell with stderr folded into stdout.
inline CommandResult run_command(const std::string& command) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// The whole file as bytes ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every file under `dir`: its path relative to `dir` -> its bytes (to compare two output trees).
inline std::map<std::string, std::string> file_tree(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[std::filesystem::relative(e.path(), dir).string()] = slurp(e.path());
  return files;
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// Writes `text` to `p` (creating its folder) and returns the path as a string, for use on a command line.
inline std::string write_file(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p.string();
}

#ifdef IPBENCH_BIN
/// Runs the ipbench binary under test with `args` (stderr folded into stdout).
inline CommandResult run_ipbench(const std::string& args) { return run_command(std::string(IPBENCH_BIN) + " " + args); }
#endif

#ifdef IPBENCH_TEST_TMP
/// A scratch path IPBENCH_TEST_TMP/name, removed first; its parent exists.
inline std::filesystem::path tmp_dir(const std::string& name) {
  std::filesystem::path d = std::filesystem::path(IPBENCH_TEST_TMP) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d.parent_path());
  return d;
}
#endif

}  // namespace ipbench::test
