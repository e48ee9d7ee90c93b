#include "study/journal.hpp"

#include <cerrno>
#include <fstream>

#include "api/config.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"

namespace ipbench::study {
namespace fs = std::filesystem;
using nlohmann::json;

Journal::Journal(fs::path path, const std::string& kind, const json& run_key, bool resume) : path_(std::move(path)) {
  const std::string header = json{{"ipbench_" + kind + "_journal", 1}, {"run", run_key}}.dump();
  if (resume) {
    std::ifstream in(path_);
    std::string line;
    if (in && std::getline(in, line)) {
      if (line != header)
        throw ConfigError("--resume: " + path_.string() + " was written by another " + kind +
                          " run (other inputs, shard or ipbench revision); run without --resume to start afresh");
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
