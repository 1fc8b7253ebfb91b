// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "airpath_planning/deviation_core.hpp"

namespace airpath::planning {
namespace {

double brute_force(const std::vector<Vec2>& curve, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < curve.size(); ++i) {
    const Vec2 a = curve[i];
    const Vec2 ab = curve[i + 1] - a;
    const double len2 = ab.x * ab.x + ab.y * ab.y;
    const double t =
      len2 > 0 ? std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, norm(p - Vec2{a.x + t * ab.x, a.y + t * ab.y}));
  }
  return best;
}

TEST(Deviation, DistanceToAStraightLineIsThePerpendicularOne) {
  const std::vector<Vec2> line{{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.0}};
  const PolylineDistance d(line);
  EXPECT_NEAR(d.distance({0.25, 0.003}), 0.003, 1e-12);
  EXPECT_NEAR(d.distance({0.7, -0.01}), 0.01, 1e-12);
  EXPECT_NEAR(d.distance({1.3, 0.4}), 0.5, 1e-12);  // beyond the end: to the end point
  EXPECT_NEAR(d.length_m(), 1.0, 1e-12);
}

TEST(Deviation, RmsAndMaxOfKnownOffsets) {
  const std::vector<Vec2> line{{0.0, 0.0}, {1.0, 0.0}};
  const std::vector<Vec2> actual{{0.1, 0.001}, {0.2, -0.002}, {0.3, 0.002}, {0.4, 0.0}};
  const Deviation dev = deviation(line, actual);
  EXPECT_NEAR(dev.rms_m, std::sqrt((1.0 + 4.0 + 4.0 + 0.0) / 4.0) * 1e-3, 1e-12);
  EXPECT_NEAR(dev.max_m, 0.002, 1e-12);
  EXPECT_EQ(dev.max_index, 1u);
  EXPECT_EQ(dev.samples, 4u);
}

TEST(Deviation, GridAgreesWithBruteForceOnAFoldedCurveAndFarPoints) {
  // A figure eight sampled every ~5 mm crosses itself: the nearest segment is often on the
  // other lobe.
  std::vector<Vec2> curve;
  for (int i = 0; i <= 1200; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 1200.0;
    curve.push_back({0.6 * std::sin(t), 0.3 * std::sin(2.0 * t)});
  }
  const PolylineDistance d(curve);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> near(-0.8, 0.8);
  std::uniform_real_distribution<double> far(-500.0, 500.0);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p = k % 10 == 0 ? Vec2{far(rng), far(rng)} : Vec2{near(rng), near(rng)};
    ASSERT_NEAR(d.distance(p), brute_force(curve, p), 1e-12) << p.x << "," << p.y;
  }
}

TEST(Deviation, RejectsEmptyAndNonFiniteInput) {
  const std::vector<Vec2> none;
  EXPECT_THROW(PolylineDistance{none}, std::invalid_argument);
  const std::vector<Vec2> bad{{0.0, 0.0}, {std::nan(""), 1.0}};
  EXPECT_THROW(PolylineDistance{bad}, std::invalid_argument);
  const std::vector<Vec2> line{{0.0, 0.0}, {1.0, 0.0}};
  EXPECT_THROW(deviation(line, none), std::invalid_argument);
}

TEST(Deviation, SinglePointCurve) {
  const std::vector<Vec2> one{{1.0, 1.0}};
  EXPECT_NEAR(PolylineDistance(one).distance({1.0, 2.0}), 1.0, 1e-12);
}

}  // namespace
}  // namespace airpath::planning
