#!/usr/bin/env bash
# `ipbench slurm table4` on a real single-node Slurm: 4 tasks and the merge write the same files as a local
# `ipbench table4`; a task whose runs fail or that fails is reported with its log.
# Usage: test_slurm_table4.sh IPBENCH SOURCE_DIR WORK_DIR FAULTY_PLUGIN
. "$(dirname "$0")/slurm_test_lib.sh"

# The whole ctms table (1664 items, figures included): about 80 s of CPU, so 1-2 minutes per run on 2 cores.
same_as_local table4-ctms table4 --preset ctms
# A controller that throws fails its own items: every task exits 1 with a whole shard, the merge still writes the
# tables (exit 1, as locally) and ipbench slurm names a task.
EXPECT_RC=1 same_as_local table4-faulty table4 --preset ctms --spec "$src/tests/table4/data/small_spec.yaml" \
  --no-figures --plugin "$faulty_plugin" --set controllers.faulty.fault=throw
failing_task table4-failing table4 --preset ctms --spec "$work/no-such-spec.yaml"
finish
