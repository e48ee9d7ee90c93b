#pragma once
// `ipbench report` (docs/report.md): the static site made from what the other commands wrote.
#include <ostream>

#include "site/site.hpp"

namespace ipbench::commands {

/// `ipbench report [RESULTS_DIR] [--out DIR]`: write_report, returning the exit code (0).
int command_report(const site::ReportOptions& options, std::ostream& log);

}  // namespace ipbench::commands
