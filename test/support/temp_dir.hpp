#pragma once
// A test fixture with a fresh directory of its own per test, removed afterwards, and a helper
// that writes a file into it.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace p3dx::test {

class TempDirTest : public ::testing::Test {
 protected:
  /// @p prefix names the suite in the directory's name (several suites may run at once).
  explicit TempDirTest(std::string prefix) : prefix_(std::move(prefix)) {}

  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Writes @p content (bytes as given) to @p name in the directory; returns its path.
  std::string write(const std::string& name, const std::string& content) {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace p3dx::test
