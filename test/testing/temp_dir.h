#pragma once
// A fresh temporary folder per test, removed afterwards.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <stdexcept>
#include <unistd.h>
#include <cstdlib>

namespace pdlvo::testing {

class TempDir {
 public:
  // A new folder named after the running test, unique (mkdtemp), so that
  // several in one test (or one kept by a static) never collide.
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = (std::filesystem::temp_directory_path() /
                        ("pdlvo_test_" + std::string(info->test_suite_name()) + "_" + info->name() + "_XXXXXX"))
                           .string();
    if (::mkdtemp(name.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + name);
    path_ = name;
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path() const { return path_.string(); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  void Write(const std::string& name, const std::string& content) const {
    std::filesystem::create_directories((path_ / name).parent_path());
    std::ofstream(path_ / name, std::ios::binary) << content;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace pdlvo::testing
