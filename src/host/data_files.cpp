#include "host/data_files.hpp"

#include <filesystem>

namespace ipbench::host {
namespace fs = std::filesystem;

std::string data_dir() {
  // An installed binary finds its files beside it; a build-tree binary has no share/ipbench above it.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path share = exe.parent_path().parent_path() / "share" / "ipbench";
    if (fs::is_directory(share / "scenarios", ec)) return share.string();
  }
  return IPBENCH_SOURCE_DIR;
}

std::string data_file(const std::string& relative) { return (fs::path(data_dir()) / relative).string(); }

}  // namespace ipbench::host
