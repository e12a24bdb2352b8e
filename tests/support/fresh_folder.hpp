#pragma once
// A fresh folder for a test's files under the temporary directory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace semiactive::testing {

/// <tmp>/semiactive_<name>_<suite>.<test>, removed first if it exists, then created empty. ctest runs each
/// test in its own process, in parallel: a helper that several tests call with the same name still gets
/// one folder per test (outside a test: per process).
inline std::filesystem::path fresh_folder(const std::string& name) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string owner = test != nullptr ? std::string(test->test_suite_name()) + "." + test->name()
                                            : "pid" + std::to_string(::getpid());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("semiactive_" + name + "_" + owner);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace semiactive::testing
