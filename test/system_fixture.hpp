// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_SYSTEM_TESTS__SYSTEM_FIXTURE_HPP_
#define AIRPATH_SYSTEM_TESTS__SYSTEM_FIXTURE_HPP_

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "airpath_cli/subprocess.hpp"

namespace airpath::system_tests {

/// Bound of every command a test runs, s: long enough for a loaded machine, short enough that a
/// hang fails the test instead of the CI job.
inline constexpr double kCommandTimeout = 60.0;

/// A temporary folder and a DDS domain of its own for each test.
class SystemTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("airpath_system_" + std::to_string(getpid()) + "_" + info->name());
    std::filesystem::create_directories(dir_);
    // Distinct per test binary and per test, within Cyclone's 0..230.
    static int sequence = 0;
    domain_ = 1 + (getpid() * 7 + sequence++) % 229;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Writes 'text' to 'name' in the test's folder; returns the path.
  std::string write(const std::string& name, const std::string& text) const {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  /// `airpath args...` as a command line for cli::Subprocess.
  static std::vector<std::string> airpath(std::vector<std::string> args) {
    args.insert(args.begin(), AIRPATH_EXE);
    return args;
  }

  /// Runs `airpath args...` to completion.
  static cli::CommandResult run(const std::vector<std::string>& args,
                                double timeout_s = kCommandTimeout) {
    return cli::run_command(airpath(args), {}, timeout_s);
  }

  std::string domain() const { return std::to_string(domain_); }

  std::filesystem::path dir_;
  int domain_ = 0;
};

/// How often 'needle' occurs in 'text'.
inline size_t count_of(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++n;
  }
  return n;
}

/// Whether the supervisor's log 'err' says that process 'name' ended cleanly: exit code 0, or
/// killed by the stop signal it was sent before its host could handle it.
inline bool stopped_cleanly(const std::string& err, const std::string& name) {
  return err.find("process '" + name + "' exited with code 0") != std::string::npos ||
         err.find("process '" + name + "' stopped by signal") != std::string::npos;
}

}  // namespace airpath::system_tests

#endif  // AIRPATH_SYSTEM_TESTS__SYSTEM_FIXTURE_HPP_
