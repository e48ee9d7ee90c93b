#pragma once
// The --shard K/N protocol of table4 and sweep: which work items a shard runs, and reading the shard files
// (DIR/shard-K-of-N.json) that `ipbench merge` combines.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace ipbench::study {

/// True when item `index` of the work list belongs to shard `shard_index` (1-based) of `shard_count`; every item
/// belongs to the run when shard_count is 0 (no sharding).
bool in_shard(std::size_t index, int shard_index, int shard_count);

/// The shard files of each folder (shard-*.json, sorted by name), parsed. Throws ConfigError naming the folder
/// when it is not one or holds none, and naming the file when it is not JSON.
std::vector<std::pair<std::filesystem::path, nlohmann::json>> read_shard_files(const std::vector<std::string>& dirs);

}  // namespace ipbench::study
