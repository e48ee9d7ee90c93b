#include "study/journal.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <fstream>
#include <set>

#include "api/config.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"

namespace ipbench::study {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string first_difference(const json& a, const json& b, const std::string& path) {
  if (a.type() != b.type()) return path.empty() ? "(the whole value)" : path;
  if (a.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      const std::string p = path.empty() ? k : path + "." + k;
      if (!a.contains(k) || !b.contains(k)) return p;
      const std::string d = first_difference(a.at(k), b.at(k), p);
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return path;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string d = first_difference(a[i], b[i], fmt::format("{}[{}]", path, i));
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : (path.empty() ? "(the whole value)" : path);
}

// A value as a message shows it: short, on one line.
std::string shown(const json& v) {
  std::string text = v.is_string() ? v.get<std::string>() : v.dump();
  if (text.size() > 24) text = text.substr(0, 21) + "...";
  return text;
}

}  // namespace

std::string key_difference(const json& a, const json& b) {
  const std::string path = first_difference(a, b, "");
  if (path.empty()) return "";
  try {
    std::string p;
    for (char c : path) p += c == '.' ? '/' : c;
    const json::json_pointer pointer("/" + p);
    if (a.contains(pointer) && b.contains(pointer))
      return path + " differs: " + shown(a.at(pointer)) + " against " + shown(b.at(pointer));
  } catch (const std::exception&) {
  }
  return path + " differs";
}

namespace {

std::string journal_header(const std::string& kind, const json& run_key) {
  return json{{"ipbench_" + kind + "_journal", 1}, {"run", run_key}}.dump();
}

// ConfigError naming what differs unless `line`, a journal's first line, is the header of this run.
void check_header(const fs::path& path, const std::string& kind, const json& run_key, const std::string& line) {
  if (line == journal_header(kind, run_key)) return;
  std::string what = "other inputs, shard or ipbench revision";
  try {
    const std::string d = key_difference(json::parse(line).at("run"), run_key);
    if (!d.empty()) what = d;
  } catch (const std::exception&) {
  }
  throw ConfigError("--resume: " + path.string() + " was written by another " + kind + " run (" + what +
                    "); run without --resume to start afresh");
}

}  // namespace

void Journal::check(const fs::path& path, const std::string& kind, const json& run_key) {
  std::ifstream in(path);
  std::string line;
  if (in && std::getline(in, line)) check_header(path, kind, run_key, line);
}

Journal::Journal(fs::path path, const std::string& kind, const json& run_key, bool resume) : path_(std::move(path)) {
  const std::string header = journal_header(kind, run_key);
  if (resume) {
    std::ifstream in(path_);
    std::string line;
    if (in && std::getline(in, line)) {
      check_header(path_, kind, run_key, line);
      while (std::getline(in, line)) {
        if (in.eof()) break;  // a last line without its newline was cut by the kill: that item runs again
        try {
          json j = json::parse(line);
          const std::string id = j.at("id").get<std::string>();
          j.erase("id");
          loaded_[id] = std::move(j);
        } catch (const std::exception&) {
          break;
        }
      }
    }
  }
  fs::create_directories(path_.parent_path());
  // Rewritten with what was kept, so a torn last line never sits in the middle of the file.
  std::string keep = header + "\n";
  for (const auto& [id, r] : loaded_) {
    json j = r;
    j["id"] = id;
    keep += j.dump() + "\n";
  }
  outputs::write_file_atomic(path_.string(), keep);
  file_ = std::fopen(path_.c_str(), "ab");
  if (!file_) throw outputs::io_error(path_.string(), "cannot open the resume journal", errno);
}

Journal::~Journal() {
  if (file_) std::fclose(file_);
}

void Journal::append(const std::string& id, const json& record) {
  json j = record;
  j["id"] = id;
  const std::string line = j.dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0)
    throw outputs::io_error(path_.string(), "cannot write the resume journal", errno);
}

void Journal::remove() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  fs::remove(path_, ec);
}

}  // namespace ipbench::study
