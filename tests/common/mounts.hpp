// Scratch mounts for the tests of outputs: a tiny tmpfs (a full disk) and a read-only one. Root bypasses file
// modes, so read-only and full folders have to be real mounts; tests skip (with the reason) where mounting is not
// permitted.
#pragma once

#include <sys/mount.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ipbench::test {

/// A tmpfs of `size` (mount's syntax, e.g. "64k") on `dir`, read-only when asked, unmounted when destroyed.
class ScratchMount {
 public:
  ScratchMount(const std::filesystem::path& dir, const std::string& size, bool read_only = false) : dir_(dir) {
    std::filesystem::create_directories(dir);
    if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) != 0) {
      error_ = std::string("mounting a tmpfs is not permitted here: ") + std::strerror(errno);
      return;
    }
    mounted_ = true;
    if (read_only && ::mount(nullptr, dir.c_str(), nullptr, MS_REMOUNT | MS_RDONLY, nullptr) != 0)
      error_ = std::string("remounting read-only is not permitted here: ") + std::strerror(errno);
  }
  ~ScratchMount() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  ScratchMount(const ScratchMount&) = delete;
  ScratchMount& operator=(const ScratchMount&) = delete;

  /// Empty when the mount is ready; otherwise why not (for GTEST_SKIP).
  const std::string& error() const { return error_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  bool mounted_ = false;
  std::string error_;
};

/// Removes `dir` and everything below it, first detaching mounts a killed test left there (they would make
/// the removal fail with "Device or resource busy").
inline void remove_tree(const std::filesystem::path& dir) {
  std::ifstream mounts("/proc/self/mounts");
  std::string device, point, rest;
  const std::string prefix = std::filesystem::absolute(dir).lexically_normal().string() + "/";
  while (mounts >> device >> point && std::getline(mounts, rest))
    if (point.rfind(prefix, 0) == 0) ::umount2(point.c_str(), MNT_DETACH);
  std::filesystem::remove_all(dir);
}

/// Every entry under `dir` (recursively, dotfiles included), as paths relative to it, sorted.
inline std::vector<std::string> tree(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
    out.push_back(std::filesystem::relative(it->path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace ipbench::test
