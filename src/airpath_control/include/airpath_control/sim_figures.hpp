// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CONTROL__SIM_FIGURES_HPP_
#define AIRPATH_CONTROL__SIM_FIGURES_HPP_

#include <string>
#include <vector>

#include "airpath_control/controller_core.hpp"

namespace airpath::control::sim {

/// A floor path as points (`map`, m) for the closed-loop benchmarks.
struct Figure {
  std::string name;
  std::vector<Vec2> points;
};

/// The benchmarks' paths, in this order: the seed's two kinds, "gentle" (y = 0.25 sin(2 pi x /
/// 3), min radius ~0.9 m) and "high_jerk" (tightest radius 0.15 m), then the drawn figures
/// "circle" (r 0.5 m), "figure_eight" (1.6 m x 0.8 m) and "s_curve" (two semicircles, r 0.3 m).
std::vector<Figure> figures();

}  // namespace airpath::control::sim

#endif  // AIRPATH_CONTROL__SIM_FIGURES_HPP_
