// Reads a table of defaults out of a docs page: the rows "| `KEY` | VALUE | ..." between <!-- MARKER --> and
// <!-- /MARKER -->, for the tests that keep a component's default.yaml and its documentation in step.
#pragma once

#include <fstream>
#include <map>
#include <string>

namespace ipbench::test {

/// KEY -> VALUE (trimmed) of the rows between the markers of `marker` in the file at `path`.
inline std::map<std::string, std::string> documented_defaults(const std::string& path, const std::string& marker) {
  std::ifstream in(path);
  std::map<std::string, std::string> documented;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find("<!-- " + marker) != std::string::npos) inside = true;
    if (line.find("<!-- /" + marker) != std::string::npos) inside = false;
    if (!inside || line.rfind("| `", 0) != 0) continue;
    const auto k0 = line.find('`') + 1, k1 = line.find('`', k0);
    const auto c0 = line.find('|', k1) + 1, c1 = line.find('|', c0);
    std::string cell = line.substr(c0, c1 - c0);
    cell = cell.substr(cell.find_first_not_of(' '), cell.find_last_not_of(' ') - cell.find_first_not_of(' ') + 1);
    documented[line.substr(k0, k1 - k0)] = cell;
  }
  return documented;
}

}  // namespace ipbench::test
