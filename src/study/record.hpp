#pragma once
// One result record for every study: a work item's result is a JSON object, and an item whose worker failed (a
// controller that crashed, hung, ran out of memory, or threw outside a run) is recorded in one shape everywhere:
// {"failed": true, "failure_reason": NAME, "failure_detail": TEXT, "failure_time_s": t or null}.
#include <nlohmann/json.hpp>

#include "engine/process_pool.hpp"

namespace ipbench::study {

/// The record of an item whose worker failed (the shape every study writes; metrics keys are added by callers).
nlohmann::json failure_record(const engine::WorkerFailure& failure);

/// True when a record (an item result, a run's metrics) carries a failure reason that is the controller's own
/// fault: NaN, a failed status, an exception, a crash, a deadline or its memory limit.
bool is_fault(const nlohmann::json& record);

/// True when a record is exactly a failure_record (its worker failed before the item produced its own result).
bool is_worker_failure(const nlohmann::json& record);

}  // namespace ipbench::study
