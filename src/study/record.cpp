#include "study/record.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace ipbench::study {
using nlohmann::json;

json failure_record(const engine::WorkerFailure& f) {
  return {{"failed", true}, {"failure_reason", sim::failure_reason_name(f.reason)}, {"failure_detail", f.detail},
          {"failure_time_s", std::isfinite(f.t_s) ? json(f.t_s) : json(nullptr)}};
}

bool is_worker_failure(const json& record) {
  return record.is_object() && record.size() == 4 && record.contains("failure_reason") &&
         record.contains("failure_detail") && record.contains("failure_time_s") && record.value("failed", false);
}

bool is_fault(const json& record) {
  static const std::vector<std::string> faults = [] {
    std::vector<std::string> names;
    for (auto r : {sim::FailureReason::controller_failed, sim::FailureReason::controller_nan,
                   sim::FailureReason::controller_exception, sim::FailureReason::controller_crashed,
                   sim::FailureReason::controller_timeout, sim::FailureReason::controller_out_of_memory})
      names.push_back(sim::failure_reason_name(r));
    return names;
  }();
  if (!record.is_object()) return false;
  const auto it = record.find("failure_reason");
  return it != record.end() && it->is_string() &&
         std::find(faults.begin(), faults.end(), it->get<std::string>()) != faults.end();
}

}  // namespace ipbench::study
