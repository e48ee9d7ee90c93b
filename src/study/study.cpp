#include "study/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "api/config.hpp"
#include "outputs/writers.hpp"
#include "study/journal.hpp"
#include "study/record.hpp"
#include "study/shards.hpp"

namespace ipbench::study {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kShardMark = "ipbench_shard";

// The first key at which two JSON values differ, as a dotted path ("" when they are equal).
}  // namespace

bool Shard::holds(std::size_t i) const { return in_shard(i, index, count); }

std::string Shard::file_name() const { return fmt::format("shard-{}-of-{}.json", index, count); }

Shard parse_shard(const std::string& text) {
  Shard s;
  if (text.empty()) return s;
  int k = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || n < 1 || k < 1 || k > n || !in.eof())
    throw ConfigError("--shard " + text + ": expected K/N with 1 <= K <= N, e.g. --shard 2/4");
  s.index = k;
  s.count = n;
  return s;
}

void StudyKey::pin() {
  pinned_ = json();
  pinned_ = identity();
}

json StudyKey::identity() const {
  if (!pinned_.is_null()) return pinned_;
  const json p = outputs::provenance_json();
  json plugin_sha256 = json::object();
  for (const auto& [name, f] : plugins.items()) plugin_sha256[name] = f.value("sha256", json());
  return {{"kind", kind},
          {"spec", spec},
          {"overrides", overrides},
          {"plugin_sha256", plugin_sha256},
          {"ipbench", p.value("ipbench_version", json())},
          {"revision", p.value("git_revision", json())},
          {"dirty", p.value("git_tree_dirty", json())}};
}

namespace {

json run_key(const StudyKey& key, const RunOptions& o) {
  json k = key.identity();
  k["shard"] = {o.shard.index, o.shard.count};
  return k;
}

}  // namespace

void check_resume(const StudyKey& key, const RunOptions& o) {
  if (o.resume) Journal::check(o.journal, key.kind, run_key(key, o));
}

Records run_study(const StudyKey& key, const std::vector<std::string>& ids, const std::function<json(std::size_t)>& run,
                  const RunOptions& o, RunSummary* summary,
                  const std::function<json(std::size_t, const engine::WorkerFailure&)>& on_failure,
                  const std::function<bool(std::size_t)>& skip) {
  Journal journal(o.journal, key.kind, run_key(key, o), o.resume);
  Records records;
  std::vector<std::size_t> remaining;
  RunSummary s;
  s.planned = ids.size();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!o.shard.holds(i)) continue;
    ++s.in_shard;
    if (skip && skip(i)) continue;
    const auto done = journal.loaded().find(ids[i]);
    if (done != journal.loaded().end()) {
      records[ids[i]] = done->second.at("v");
      ++s.resumed;
    } else {
      remaining.push_back(i);
    }
  }
  s.ran = remaining.size();
  if (summary) *summary = s;
  if (remaining.empty()) return records;
  engine::IsolationOptions iso = o.isolation;
  iso.label = [&](std::size_t k) { return ids[remaining[k]]; };
  engine::Codec<json> codec{[](const json& j) {
                              const std::vector<std::uint8_t> b = json::to_cbor(j);
                              return std::string(b.begin(), b.end());
                            },
                            [](const std::string& bytes) { return json::from_cbor(bytes); },
                            [&](std::size_t k, const engine::WorkerFailure& f) {
                              return on_failure ? on_failure(remaining[k], f) : failure_record(f);
                            }};
  engine::map_contained<json>(
      remaining.size(), [&](std::size_t k) { return run(remaining[k]); }, codec, o.work, iso,
      [&](std::size_t k, const json& r) {
        const std::string& id = ids[remaining[k]];
        records[id] = r;
        journal.append(id, {{"v", r}});
      });
  return records;
}

void finish_journal(const fs::path& journal) {
  std::error_code ec;
  fs::remove(journal, ec);
}

std::string shard_document(const StudyKey& key, const Shard& shard, const Records& records) {
  const json doc = {{kShardMark, 1}, {"kind", key.kind}, {"shard", shard.index}, {"of", shard.count},
                    {"study", key.identity()}, {"source", key.source}, {"items", records}};
  return doc.dump(1) + "\n";
}

MergedShards read_shards(const std::vector<std::string>& dirs) {
  MergedShards m;
  std::optional<json> identity;
  fs::path first;
  for (const auto& [f, j] : read_shard_files(dirs)) {
    if (!j.is_object() || !j.contains(kShardMark) || !j.contains("study") || !j.contains("items"))
      throw ConfigError(f.string() + ": not a shard file of this ipbench (no ipbench_shard, study and items; "
                                     "shards of an older ipbench must be run again)");
    const json& id = j.at("study");
    if (!identity) {
      identity = id;
      first = f;
      m.kind = id.at("kind").get<std::string>();
      m.spec = id.at("spec");
      m.overrides = id.at("overrides");
      m.source = j.value("source", json());
      m.plugin_sha256 = id.value("plugin_sha256", json::object());
      m.shard_count = j.at("of").get<int>();
    } else if (id != *identity) {
      throw ConfigError(f.string() + ": a shard of another study than " + first.string() + " (" +
                        key_difference(*identity, id) + "); merge only shards of one command line");
    } else if (j.at("of").get<int>() != m.shard_count) {
      throw ConfigError(f.string() + ": a shard of " + std::to_string(j.at("of").get<int>()) + " where " +
                        first.string() + " is one of " + std::to_string(m.shard_count));
    }
    for (const auto& [k, v] : j.at("items").items()) m.records[k] = v;
    m.files.push_back(f);
  }
  return m;
}

void check_kind(const MergedShards& shards, const std::string& want) {
  if (shards.kind != want)
    throw ConfigError((shards.files.empty() ? std::string("merge") : shards.files.front().string()) + ": a " + shards.kind +
                      " shard, not a " + want + " one");
}

std::string shard_kind(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind("shard-", 0) == 0 && e.path().extension() == ".json") files.push_back(e.path());
  if (files.empty()) return "";
  std::sort(files.begin(), files.end());
  std::ifstream in(files.front());
  try {
    const json j = json::parse(in);
    return j.contains(kShardMark) ? j.value("kind", std::string()) : std::string();
  } catch (const std::exception&) {
    return "";
  }
}

void check_plugins(const MergedShards& shards, const json& now) {
  auto short_hash = [](const json& v) { return v.is_string() ? v.get<std::string>().substr(0, 12) : v.dump(); };
  for (const auto& [name, f] : now.items()) {
    const json sha = f.value("sha256", json());
    if (!shards.plugin_sha256.contains(name))
      throw ConfigError(f.value("library", name) + ": plugin controller '" + name +
                        "' was not loaded by the shards' runs; merge with the plugins the shards ran");
    if (shards.plugin_sha256.at(name) != sha)
      throw ConfigError(f.value("library", name) + ": the plugin library of '" + name +
                        "' changed since the shards ran (SHA-256 " + short_hash(shards.plugin_sha256.at(name)) +
                        "... in the shards, " + short_hash(sha) + "... now); run the shards again with one build");
  }
  for (const auto& [name, sha] : shards.plugin_sha256.items())
    if (!now.contains(name))
      throw ConfigError(shards.files.front().string() + ": the shards ran plugin controller '" + name +
                        "', which the merge did not load; pass the same --plugin as the shards");
}

bool report_faults(const Records& records, const std::string& kind, std::ostream& log) {
  int faults = 0;
  std::string first;
  for (const auto& [id, m] : records)
    if (is_fault(m) && faults++ == 0)
      first = id + ": " + m.value("failure_reason", std::string()) + ": " + m.value("failure_detail", std::string());
  if (faults) log << kind << ": " << faults << " runs failed by their controller's own fault, first " << first << "\n";
  return faults > 0;
}

void check_complete(const std::vector<std::string>& ids, const Records& records) {
  for (const auto& id : ids)
    if (!records.count(id)) throw ConfigError("merge: missing result for item " + id + " (a shard is missing)");
}

}  // namespace ipbench::study
