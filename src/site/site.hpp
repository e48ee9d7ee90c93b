#pragma once
// `ipbench report`: a static site (index.html, styles, scripts, data and copies of the files it shows) made from
// the outputs the other commands wrote under a results folder. It opens with who leads which row per preset
// (Table 4, the tuned fronts, stress), computed from their JSON; then Table 4 (paper beside ours, the best of each
// row marked), the figures, interactive trace plots (Chart.js from Debian's libjs-chart.js, copied in with its
// licence), the comparison videos, tuning results, stress studies and sweeps. It needs no network and no server:
// every byte it shows is inside the site, so it opens from file:// and can be moved or archived as one folder
// (docs/report.md).
#include <ostream>
#include <string>

namespace ipbench::site {

/// Where the report reads from and writes to.
struct ReportOptions {
  std::string results_dir = "results";  ///< the folder the commands wrote into (searched 4 levels deep)
  std::string out_dir;                  ///< the site's folder; "" = RESULTS_DIR/report
  /// Debian's libjs-chart.js (3.x, the UMD build) and its copyright file, copied into the site.
  std::string chart_js = "/usr/share/javascript/chart.js/chart.min.js";
  std::string chart_js_licence = "/usr/share/doc/libjs-chart.js/copyright";
};

/// What one report holds, counted for the log line and for tests.
struct ReportSummary {
  int tables = 0;    ///< Table 4 folders (one per preset and table set)
  int figures = 0;   ///< PNG images shown
  int runs = 0;      ///< `ipbench run` folders with interactive trace plots
  int videos = 0;    ///< `ipbench render` videos
  int tunings = 0;   ///< `ipbench tune` folders
  int sweeps = 0;    ///< `ipbench sweep` folders
  int stresses = 0;  ///< `ipbench stress` folders (stress.json)
  std::string index; ///< the final path of index.html
};

/// Writes the site as a unit (an OutputFolder: the previous site stays whole until the new one is complete).
/// Throws ConfigError (exit 2) when RESULTS_DIR is missing or holds no ipbench output, when an output's JSON or
/// CSV cannot be read (naming the file), or when Chart.js is not installed; IoError (exit 3) when it cannot write.
ReportSummary write_report(const ReportOptions& options, std::ostream& log);

}  // namespace ipbench::site
