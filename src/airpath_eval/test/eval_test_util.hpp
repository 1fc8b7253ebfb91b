// Copyright 2026 airpath developers. Apache-2.0.
// Hand-made runs for the tests: a straight planned line and actual points at a known offset.
#ifndef AIRPATH_EVAL__TEST__EVAL_TEST_UTIL_HPP_
#define AIRPATH_EVAL__TEST__EVAL_TEST_UTIL_HPP_

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "airpath_eval/evaluator_core.hpp"

namespace airpath::eval::test {

/// Planned: y = 0 from x = 0 to 'length_m' every 5 mm, at 0.2 m/s.
inline std::vector<PlannedSample> straight_plan(double length_m = 1.0) {
  std::vector<PlannedSample> out;
  const int n = static_cast<int>(std::lround(length_m / 0.005));
  for (int i = 0; i <= n; ++i) {
    const double s = length_m * i / n;
    out.push_back({s, s / 0.2, s, 0.0, 0.0, 0.0, 0.2});
  }
  return out;
}

/// Actual: 'count' points from x = 0.1 to 0.9 m at y = 'offset_m', 0.05 s apart.
inline std::vector<ActualSample> offset_run(double offset_m, int count = 81) {
  std::vector<ActualSample> out;
  for (int i = 0; i < count; ++i) {
    out.push_back({0.05 * i, 0.1 + 0.8 * i / (count - 1), offset_m, 0.0, 0});
  }
  return out;
}

/// A fresh folder under /tmp, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("airpath_eval_" + tag + "_" + std::to_string(getpid()) + "_" +
             std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return (path_ / name).string();
  }

 private:
  std::filesystem::path path_;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace airpath::eval::test

#endif  // AIRPATH_EVAL__TEST__EVAL_TEST_UTIL_HPP_
