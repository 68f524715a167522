// Test helper: a temporary PNG path, removed when the helper goes out of scope.
#pragma once

#include <filesystem>
#include <string>

namespace trailscope::eval::testing {

class TempPng {
 public:
  explicit TempPng(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("trailscope_eval_" + name + ".png")) {}
  ~TempPng() { std::filesystem::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace trailscope::eval::testing
