// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_control/sim_figures.hpp"

#include <cmath>
#include <numbers>

namespace airpath::control::sim {

std::vector<Figure> figures() {
  std::vector<Figure> out;
  const double pi = std::numbers::pi;
  {  // the seed's gentle kind: y = 0.25 sin(2 pi x / 3), min radius ~0.9 m
    Figure f{"gentle", {}};
    for (int i = 0; i <= 30; ++i) {
      const double x = 0.1 * i;
      f.points.push_back({x, 0.25 * std::sin(2.0 * pi * x / 3.0)});
    }
    out.push_back(f);
  }
  {  // high jerk: y = A sin(2 pi x / 0.8) with A k^2 = 1 / 0.15 m (tightest radius 0.15 m)
    Figure f{"high_jerk", {}};
    const double k = 2.0 * pi / 0.8;
    const double a = 1.0 / (0.15 * k * k);
    for (int i = 0; i <= 48; ++i) {
      const double x = 0.05 * i;
      f.points.push_back({x, a * std::sin(k * x)});
    }
    out.push_back(f);
  }
  {  // circle, radius 0.5 m, counter-clockwise from the origin heading +x
    Figure f{"circle", {}};
    for (int i = 0; i <= 32; ++i) {
      const double t = 2.0 * pi * i / 32.0 - pi / 2.0;
      f.points.push_back({0.5 * std::cos(t), 0.5 + 0.5 * std::sin(t)});
    }
    out.push_back(f);
  }
  {  // figure eight (lemniscate of Gerono), 1.6 m x 0.8 m
    Figure f{"figure_eight", {}};
    for (int i = 0; i <= 48; ++i) {
      const double t = 2.0 * pi * i / 48.0;
      f.points.push_back({0.8 * std::sin(t), 0.8 * std::sin(t) * std::cos(t)});
    }
    out.push_back(f);
  }
  {  // S curve: two opposite semicircles of radius 0.3 m
    Figure f{"s_curve", {}};
    for (int i = 0; i <= 12; ++i) {
      const double p = pi - pi * i / 12.0;
      f.points.push_back({0.3 + 0.3 * std::cos(p), 0.3 * std::sin(p)});
    }
    for (int i = 1; i <= 12; ++i) {
      const double p = pi + pi * i / 12.0;
      f.points.push_back({0.9 + 0.3 * std::cos(p), 0.3 * std::sin(p)});
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace airpath::control::sim
