#include "commands/report.hpp"

namespace ipbench::commands {

int command_report(const site::ReportOptions& o, std::ostream& log) {
  site::write_report(o, log);
  return 0;
}

}  // namespace ipbench::commands
