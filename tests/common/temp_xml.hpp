// A model file written for one test and removed after it (tests that load hand-written MJCF).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ipbench::test {

class TempXml {
 public:
  /// Writes xml to <temp>/ipbench_test_<tag>_<pid>.xml.
  TempXml(const std::string& tag, const std::string& xml)
      : path_((std::filesystem::temp_directory_path() / ("ipbench_test_" + tag + "_" + std::to_string(::getpid()) + ".xml"))
                  .string()) {
    std::ofstream(path_) << xml;
  }
  ~TempXml() { std::filesystem::remove(path_); }
  TempXml(const TempXml&) = delete;
  TempXml& operator=(const TempXml&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace ipbench::test
