#pragma once
// The study engine every many-run command uses (table4, sweep, tune): a plan of items, each with a stable id;
// --shard K/N (which items a shard runs); the resume journal; isolated execution through the engine with one
// failure record; shard files that carry their kind, the resolved spec and every override; and one merge that
// refuses shards of different studies with one line. A study's results depend only on its items, so --jobs,
// --shard + merge and --resume give the bytes of one uninterrupted run.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "engine/process_pool.hpp"

namespace ipbench::study {

/// --shard K/N: 1-based K of N; count 0 = not sharded (every item runs).
struct Shard {
  int index = 0;
  int count = 0;
  bool active() const { return count > 0; }
  /// True when item `i` of the plan belongs to this shard (items are dealt round-robin).
  bool holds(std::size_t i) const;
  /// "shard-K-of-N.json".
  std::string file_name() const;
};
/// Parses "K/N" (1 <= K <= N); "" = not sharded. ConfigError "--shard TEXT: expected K/N ...".
Shard parse_shard(const std::string& text);

/// What decides a study's results, recorded in its journal, its shard files and its outputs' provenance: the kind
/// ("table4", "sweep", "tune"), the resolved spec (every default filled in, independent of how paths were written)
/// and every override the command applied (--set, --controller, --preset, --plugin, --tuned, ...).
struct StudyKey {
  std::string kind;
  nlohmann::json spec;
  nlohmann::json overrides = nlohmann::json::object();
  /// The plugin controllers the study can use, host::plugin_fingerprints(): their SHA-256 is part of the identity
  /// (the library paths are not, like `source`).
  nlohmann::json plugins = nlohmann::json::object();
  /// Where the spec came from (e.g. the sweep file's absolute path), written into shard files for the merge to find
  /// it again, but not part of the identity: shards run from other folders or mounts still merge.
  nlohmann::json source;
  /// kind, spec, overrides, each plugin's SHA-256 and the ipbench revision (and whether its tree was dirty) as one JSON object.
  nlohmann::json identity() const;
  /// Computes identity() once and returns that from now on: a study of many run_study calls (stress rounds) keeps
  /// one identity even when the source tree is committed while it runs.
  void pin();

 private:
  nlohmann::json pinned_;

 public:
};

/// How a study's items run.
struct RunOptions {
  Shard shard;
  bool resume = false;
  std::filesystem::path journal;  ///< the resume journal's path (beside the output, hidden)
  engine::WorkOptions work;       ///< jobs, progress unit and stream
  engine::IsolationOptions isolation;
};

/// Item results by id.
using Records = std::map<std::string, nlohmann::json>;

/// What run_study did.
struct RunSummary {
  std::size_t planned = 0;   ///< items of the whole plan
  std::size_t in_shard = 0;  ///< items of this shard (all of them when not sharded)
  std::size_t resumed = 0;   ///< read back from the journal
  std::size_t ran = 0;
};

/// With options.resume, ConfigError (one line, naming what differs: an input, a plugin's SHA-256, the revision) when
/// the journal is another run's; call it before printing or computing anything. run_study checks it again.
void check_resume(const StudyKey& key, const RunOptions& options);

/// Runs the items of `ids` that belong to the shard and are not in the resumed journal: run(i) computes item i's
/// record (in a worker when isolation says so; a failed worker is recorded as failure_record, extended by
/// `on_failure` when given). Each record is journaled as it arrives. `skip(i)`, when given, marks items whose
/// record the caller already has (e.g. a controller whose configure() failed): they are neither run nor journaled.
/// Returns the records of the shard's items, resumed ones included. The journal is left in place: call
/// finish_journal once the outputs are committed.
Records run_study(const StudyKey& key, const std::vector<std::string>& ids,
                  const std::function<nlohmann::json(std::size_t)>& run, const RunOptions& options,
                  RunSummary* summary = nullptr,
                  const std::function<nlohmann::json(std::size_t, const engine::WorkerFailure&)>& on_failure = {},
                  const std::function<bool(std::size_t)>& skip = {});

/// Deletes a study's journal (its run finished and wrote its outputs).
void finish_journal(const std::filesystem::path& journal);

/// The document of a shard file: {"ipbench_shard": 1, "kind", "shard", "of", "study" (identity), "items"}.
std::string shard_document(const StudyKey& key, const Shard& shard, const Records& records);

/// Shard files read back and checked to belong together.
struct MergedShards {
  std::string kind;
  nlohmann::json spec;
  nlohmann::json overrides;
  nlohmann::json source;  ///< the first file's StudyKey::source
  nlohmann::json plugin_sha256 = nlohmann::json::object();  ///< {controller: SHA-256} of the plugins the shards ran
  int shard_count = 0;
  Records records;
  std::vector<std::filesystem::path> files;
};
/// Reads every shard-*.json of the folders: ConfigError (one line) when a folder holds none, a file is not a shard
/// file, or two files come from different studies (kind, spec, overrides or ipbench revision differ: the message
/// names the first thing that differs), or shard numbers repeat or are missing.
MergedShards read_shards(const std::vector<std::string>& dirs);

/// ConfigError "FILE: a KIND shard, not a WANT one" unless the shards are of kind `want`.
void check_kind(const MergedShards& shards, const std::string& want);

/// The kind recorded in the first shard file of `dir` ("" when it holds none or they are not shard files).
std::string shard_kind(const std::string& dir);

/// ConfigError "LIBRARY: the plugin library of 'NAME' changed since the shards ran (SHA-256 ... in the shards, ...
/// now)" unless the plugins the merge loaded now (`now`, host::plugin_fingerprints) are the ones the shards recorded.
void check_plugins(const MergedShards& shards, const nlohmann::json& now);

/// One log line "KIND: N runs failed by their controller's own fault, first ID: REASON: DETAIL" when any record is a
/// fault of the controller (record.hpp: is_fault); true when there were any (the command's exit code 1).
bool report_faults(const Records& records, const std::string& kind, std::ostream& log);

/// Checks that every id of the plan has a record; ConfigError naming the first missing one otherwise.
void check_complete(const std::vector<std::string>& ids, const Records& records);

}  // namespace ipbench::study
