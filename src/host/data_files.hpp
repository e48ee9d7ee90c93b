#pragma once
// Where ipbench finds its own files (the default Table 4 spec and its scenarios, the paper's values), the same
// from any working folder: "<prefix>/share/ipbench" beside an installed binary ("<prefix>/bin/ipbench"), else the
// source tree the binary was built from. Paths the user passes stay relative to the current folder.
#include <string>

namespace ipbench::host {

/// The folder holding scenarios/ and data/ (docs/outputs.md, "Where files are found").
std::string data_dir();
/// data_dir() / relative.
std::string data_file(const std::string& relative);

}  // namespace ipbench::host
