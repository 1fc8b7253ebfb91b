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
#include <vector>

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

/// Planned: an L with one corner, x from 0 to 0.5 m along y = 0 every 5 mm, the corner at
/// (0.5, 0) (at rest, heading 0) and the same place again heading +y 1 s later (the turn in
/// place), then y from 0 to 0.5 m at x = 0.5; 0.2 m/s on the legs.
inline std::vector<PlannedSample> corner_plan() {
  std::vector<PlannedSample> out;
  for (int i = 0; i <= 100; ++i) {
    const double s = 0.005 * i;
    out.push_back({s, s / 0.2, s, 0.0, 0.0, 0.0, i < 100 ? 0.2 : 0.0, i == 100});
  }
  for (int j = 0; j <= 100; ++j) {
    const double s = 0.005 * j;
    out.push_back({0.5 + s, 3.5 + s / 0.2, 0.5, s, M_PI / 2.0, 0.0, j > 0 ? 0.2 : 0.0});
  }
  return out;
}

/// Actual for corner_plan(): on the plan except within kCornerRadiusM of the corner, where it
/// is 2 mm off (x = 0.48, 0.49, 0.5 at y = -2 mm, y = 0.01, 0.02 at x = 0.502): 47 samples
/// on the first leg (x = 0 .. 0.46), those 5, 47 on the second (y = 0.04 .. 0.5), 0.05 s apart.
inline std::vector<ActualSample> corner_run() {
  std::vector<Vec2> points;
  for (int k = 0; k <= 46; ++k) {
    points.push_back({0.01 * k, 0.0});
  }
  for (const double x : {0.48, 0.49, 0.5}) {
    points.push_back({x, -0.002});
  }
  for (const double y : {0.01, 0.02}) {
    points.push_back({0.502, y});
  }
  for (int k = 4; k <= 50; ++k) {
    points.push_back({0.5, 0.01 * k});
  }
  std::vector<ActualSample> out;
  for (size_t i = 0; i < points.size(); ++i) {
    out.push_back({0.05 * static_cast<double>(i), points[i].x, points[i].y,
                   points[i].x < 0.495 ? 0.0 : M_PI / 2.0, 0});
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
