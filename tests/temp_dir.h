// A fresh folder per test case, removed at the end (shared by the tests that write files).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>

namespace vr::test {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    static int counter = 0;
    path = std::filesystem::temp_directory_path() /
           ("vrsim_test_" + std::to_string(getpid()) + "_" + tag + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return (path / name).string(); }
  // Every file name in the folder (to catch stray outputs and temporaries).
  std::set<std::string> names() const {
    std::set<std::string> all;
    for (const auto& entry : std::filesystem::directory_iterator(path))
      all.insert(entry.path().filename());
    return all;
  }
};

}  // namespace vr::test
