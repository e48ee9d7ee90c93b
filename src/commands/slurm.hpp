#pragma once
// `ipbench slurm`: a sharded command (table4, sweep, tune) as a Slurm job array, one shard per task, and one merge job
// that depends on the array; writes the batch scripts, submits them with sbatch and waits for both. Generic over
// the subcommand: it only needs `ipbench SUBCOMMAND ... --shard K/N --out DIR` to write DIR/shard-K-of-N.json and
// `ipbench merge DIR ...` to combine them (docs/slurm.md).
#include <ostream>
#include <string>
#include <vector>

namespace ipbench::commands {

struct SlurmOptions {
  std::string subcommand;         ///< table4, sweep or tune
  std::vector<std::string> args;  ///< the subcommand's own arguments (ARGS after --); not --out, --shard, --jobs
  int tasks = 0;                  ///< array tasks, one shard each (>= 1)
  std::string out_dir;            ///< DIR: the final outputs; DIR/shards and DIR/slurm beside them
  std::string partition;          ///< "" = the cluster's default partition
  int time_limit_min = 0;         ///< per job, minutes; 0 = the partition's default
  int cpus_per_task = 0;          ///< CPUs per array task, min; 0 = Slurm's default (1)
  bool wait = true;               ///< false: submit, print the job ids and return
  std::string ipbench;            ///< the ipbench binary the jobs run, absolute; "" = this program (/proc/self/exe)
  double poll_max_s = 10.0;       ///< longest pause between two squeue calls while waiting, s
};

/// The arguments after `ipbench merge DIR/shards --out DIR`: only ARGS' --isolation, since shard files record their
/// study (kind, resolved spec, every override), so the merge writes what a local `ipbench SUBCOMMAND ARGS --out DIR`
/// writes without re-reading the command's options. ConfigError for an unknown subcommand.
std::vector<std::string> merge_arguments(const std::string& subcommand, const std::vector<std::string>& args);

/// The two batch scripts as written to DIR/slurm/: the job array and the merge job.
struct SlurmScripts {
  std::string array;  ///< array.sbatch: task K runs shard K/N with --jobs = the CPUs Slurm gave it
  std::string merge;  ///< merge.sbatch: `ipbench merge DIR/shards --out DIR` + merge_arguments()
};

/// The scripts for these options, with the ipbench binary `ipbench`, DIR `out_dir` and working folder `work_dir`
/// (both absolute). Throws ConfigError on bad options.
SlurmScripts slurm_scripts(const SlurmOptions& options, const std::string& ipbench, const std::string& out_dir,
                           const std::string& work_dir);

/// `ipbench slurm`: checks the options (ConfigError, before anything is written), writes DIR/slurm/*.sbatch,
/// submits the array and the merge (--dependency=afterok), and waits. Returns 0 when every task and the merge
/// exited 0; 1 with one line naming the first failed job and its log otherwise.
int command_slurm(const SlurmOptions& options, std::ostream& log);

}  // namespace ipbench::commands
