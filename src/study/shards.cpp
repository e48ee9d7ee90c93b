#include "study/shards.hpp"

#include <algorithm>
#include <fstream>

#include "api/config.hpp"

namespace ipbench::study {
namespace fs = std::filesystem;

bool in_shard(std::size_t index, int shard_index, int shard_count) {
  return shard_count == 0 || static_cast<int>(index % static_cast<std::size_t>(shard_count)) == shard_index - 1;
}

std::vector<std::pair<fs::path, nlohmann::json>> read_shard_files(const std::vector<std::string>& dirs) {
  std::vector<std::pair<fs::path, nlohmann::json>> out;
  for (const auto& d : dirs) {
    if (!fs::is_directory(d)) throw ConfigError(d + ": not a folder with shard-K-of-N.json files");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename().string().rfind("shard-", 0) == 0 && e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw ConfigError(d + ": no shard-K-of-N.json files in this folder");
    for (const auto& f : files) {
      std::ifstream in(f);
      try {
        out.emplace_back(f, nlohmann::json::parse(in));
      } catch (const std::exception& e) {
        throw ConfigError(f.string() + ": not a shard file: " + e.what());
      }
    }
  }
  return out;
}

}  // namespace ipbench::study
