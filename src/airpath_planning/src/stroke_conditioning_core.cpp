// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/stroke_conditioning_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace airpath::planning {
namespace {

// Points closer than this (m) are one point: a hand held still, or a repeated sample.
constexpr double kSamePointM = 1e-9;

void require(bool ok, const char* message) {
  if (!ok) {
    throw std::invalid_argument(message);
  }
}

std::vector<double> arc_lengths(std::span<const Vec2> points) {
  std::vector<double> s(points.size(), 0.0);
  for (size_t i = 1; i < points.size(); ++i) {
    s[i] = s[i - 1] + norm(points[i] - points[i - 1]);
  }
  return s;
}

// The point at arc length 'at' of the polyline 'points' with arc lengths 's'.
Vec2 point_at(std::span<const Vec2> points, const std::vector<double>& s, double at) {
  const auto it = std::upper_bound(s.begin(), s.end(), at);
  if (it == s.begin()) {
    return points.front();
  }
  if (it == s.end()) {
    return points.back();
  }
  const size_t i = static_cast<size_t>(it - s.begin());
  const double span = s[i] - s[i - 1];
  const double f = span > 0.0 ? (at - s[i - 1]) / span : 0.0;
  return points[i - 1] + f * (points[i] - points[i - 1]);
}

// The distance of 'p' to the segment from 'a' to 'b'.
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double d2 = d.x * d.x + d.y * d.y;
  const double f = d2 > 0.0 ? std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / d2, 0.0, 1.0)
                            : 0.0;
  return norm(p - (a + f * d));
}

// The apex of the turn found at 'i': of the points within 'half_window_m' of it, the one
// farthest from the chord between its window's ends (the largest turn alone can be a
// neighbour: at a reversal the turn is ~180 deg on both sides of the apex). The chord, not its
// middle: at a right angle the window's ends are as far from the middle as the corner is.
size_t apex(std::span<const Vec2> points, const std::vector<double>& s, size_t i,
            double half_window_m) {
  const Vec2 a = point_at(points, s, s[i] - half_window_m);
  const Vec2 b = point_at(points, s, s[i] + half_window_m);
  size_t best = i;
  const auto lo = std::lower_bound(s.begin(), s.end(), s[i] - half_window_m);
  const auto hi = std::upper_bound(s.begin(), s.end(), s[i] + half_window_m);
  for (size_t j = std::max<size_t>(1, static_cast<size_t>(lo - s.begin()));
       j < std::min(points.size() - 1, static_cast<size_t>(hi - s.begin())); ++j) {
    if (distance_to_segment(points[j], a, b) > distance_to_segment(points[best], a, b)) {
      best = j;
    }
  }
  return best;
}

// Local quadratic fit (tricube weights over +-'window_m' of arc length) of the interior points
// of one segment; its ends stay. Each point moves by at most 'max_m'.
std::vector<Vec2> smooth(const std::vector<Vec2>& points, double window_m, double max_m) {
  std::vector<Vec2> out = points;
  if (window_m <= 0.0 || points.size() < 4) {
    return out;
  }
  const std::vector<double> s = arc_lengths(points);
  for (size_t j = 1; j + 1 < points.size(); ++j) {
    double m[5] = {0, 0, 0, 0, 0};  // sums of w t^p
    Vec2 b[3] = {};                 // sums of w t^p (D_k - D_j)
    // Adds point 'k' to the sums; false once it is outside the window.
    auto add = [&](size_t k) {
      const double t = (s[k] - s[j]) / window_m;
      if (std::abs(t) >= 1.0) {
        return false;
      }
      const double w = std::pow(1.0 - std::pow(std::abs(t), 3), 3);
      const Vec2 d = points[k] - points[j];
      double tp = 1.0;
      for (int p = 0; p < 5; ++p, tp *= t) {
        m[p] += w * tp;
        if (p < 3) {
          b[p] = b[p] + (w * tp) * d;
        }
      }
      return true;
    };
    for (size_t k = j + 1; k-- > 0 && add(k);) {
    }
    for (size_t k = j + 1; k < points.size() && add(k); ++k) {
    }
    // The constant term of the weighted least-squares quadratic (Cramer's rule on the 3x3
    // normal equations); too few points for a quadratic leave the point where it is.
    const double det = m[0] * (m[2] * m[4] - m[3] * m[3]) - m[1] * (m[1] * m[4] - m[3] * m[2]) +
                       m[2] * (m[1] * m[3] - m[2] * m[2]);
    if (!(std::abs(det) > 1e-9 * m[0] * m[2] * m[4])) {
      continue;
    }
    const double c0 = m[2] * m[4] - m[3] * m[3];
    const double c1 = -(m[1] * m[4] - m[2] * m[3]);
    const double c2 = m[1] * m[3] - m[2] * m[2];
    Vec2 shift = (1.0 / det) * (c0 * b[0] + c1 * b[1] + c2 * b[2]);
    const double moved = norm(shift);
    if (moved > max_m) {
      shift = (max_m / moved) * shift;
    }
    out[j] = points[j] + shift;
  }
  return out;
}

// The points of 'points' at least 'spacing_m' apart along it, the first and the last kept.
std::vector<Vec2> thin_out(const std::vector<Vec2>& points, double spacing_m) {
  std::vector<Vec2> out{points.front()};
  double since = 0.0;
  for (size_t i = 1; i + 1 < points.size(); ++i) {
    since += norm(points[i] - points[i - 1]);
    if (since >= spacing_m) {
      out.push_back(points[i]);
      since = 0.0;
    }
  }
  // The end replaces a kept point closer to it than half the spacing.
  if (out.size() > 1 && since + norm(points.back() - points[points.size() - 2]) < 0.5 * spacing_m) {
    out.pop_back();
  }
  out.push_back(points.back());
  return out;
}

}  // namespace

void StrokeConditioning::validate() const {
  require(std::isfinite(corner_angle_rad) && corner_angle_rad > 0.0 &&
            corner_angle_rad < std::numbers::pi,
          "corner_angle_rad must be in (0, pi)");
  require(std::isfinite(corner_window_m) && corner_window_m > 0.0,
          "corner_window_m must be a positive number of metres");
  require(std::isfinite(min_segment_m) && min_segment_m >= 0.0,
          "min_segment_m must be a number of metres >= 0");
  require(std::isfinite(hook_angle_rad) && hook_angle_rad > 0.0 &&
            hook_angle_rad <= std::numbers::pi,
          "hook_angle_rad must be in (0, pi]");
  require(std::isfinite(hook_length_m) && hook_length_m >= 0.0,
          "hook_length_m must be a number of metres >= 0 (0: no hook removal)");
  require(std::isfinite(smoothing_window_m) && smoothing_window_m >= 0.0,
          "smoothing_window_m must be a number of metres >= 0 (0: no smoothing)");
  require(std::isfinite(smoothing_max_m) && smoothing_max_m >= 0.0,
          "smoothing_max_m must be a number of metres >= 0");
  require(std::isfinite(knot_spacing_m) && knot_spacing_m >= 0.0,
          "knot_spacing_m must be a number of metres >= 0 (0: every point)");
}

std::vector<double> turning_angles(std::span<const Vec2> points, double half_window_m) {
  std::vector<double> angle(points.size(), 0.0);
  if (points.size() < 3) {
    return angle;
  }
  const std::vector<double> s = arc_lengths(points);
  for (size_t i = 1; i + 1 < points.size(); ++i) {
    const Vec2 in = points[i] - point_at(points, s, s[i] - half_window_m);
    const Vec2 out = point_at(points, s, s[i] + half_window_m) - points[i];
    angle[i] = std::atan2(cross(in, out), in.x * out.x + in.y * out.y);
  }
  return angle;
}

ConditionedStroke condition_stroke(std::span<const Vec2> floor_m,
                                   const StrokeConditioning& settings) {
  ConditionedStroke out;
  if (!settings.enabled) {
    out.segments.emplace_back(floor_m.begin(), floor_m.end());
    out.drawn.assign(floor_m.begin(), floor_m.end());
    return out;
  }
  // Distinct consecutive points, each with the index of its first repeat in 'floor_m'.
  std::vector<Vec2> points;
  std::vector<size_t> first_of;
  for (size_t i = 0; i < floor_m.size(); ++i) {
    if (points.empty() || norm(floor_m[i] - points.back()) > kSamePointM) {
      points.push_back(floor_m[i]);
      first_of.push_back(i);
    }
  }
  if (points.size() < 2) {
    throw SplineInputError("the stroke has " + std::to_string(points.size()) +
                           " distinct point(s) on the floor; a path needs at least 2");
  }
  const double half = 0.5 * settings.corner_window_m;

  // Hooks: the sharpest reversal within hook_length_m of either end, if it is sharp enough.
  size_t first = 0;
  size_t last = points.size() - 1;
  {
    const std::vector<double> s = arc_lengths(points);
    const std::vector<double> turn = turning_angles(points, half);
    const double length = s.back();
    double start_best = 0.0, end_best = 0.0;
    size_t start_at = 0, end_at = last;
    for (size_t i = 1; i < last; ++i) {
      const double a = std::abs(turn[i]);
      if (s[i] <= settings.hook_length_m && s[i] < length - s[i] && a > start_best) {
        start_best = a;
        start_at = i;
      }
      if (length - s[i] <= settings.hook_length_m && length - s[i] < s[i] && a > end_best) {
        end_best = a;
        end_at = i;
      }
    }
    // A hook is a flick before (after) the stroke: the next sharp turn beyond its apex is at
    // least twice the hook's length away; else it is the first (last) tooth of a zigzag.
    const auto lone = [&](size_t a, bool at_start) {
      const double hook_m = at_start ? s[a] : length - s[a];
      for (size_t i = 1; i < last; ++i) {
        const double d = at_start ? s[i] - s[a] : s[a] - s[i];
        if (d > settings.corner_window_m && std::abs(turn[i]) > settings.corner_angle_rad &&
            d < 2.0 * hook_m) {
          return false;
        }
      }
      return true;
    };
    if (start_best > settings.hook_angle_rad) {
      const size_t a = apex(points, s, start_at, half);
      if (lone(a, true)) {
        first = a;
      }
    }
    if (end_best > settings.hook_angle_rad) {
      const size_t a = apex(points, s, end_at, half);
      if (lone(a, false)) {
        last = std::max(first + 1, a);
      }
    }
  }
  const size_t drawn_end = last + 1 < points.size() ? first_of[last + 1] : floor_m.size();
  out.hook_points_start = first_of[first];
  out.hook_points_end = floor_m.size() - drawn_end;
  out.drawn.assign(floor_m.begin() + static_cast<std::ptrdiff_t>(first_of[first]),
                   floor_m.begin() + static_cast<std::ptrdiff_t>(drawn_end));
  points = std::vector<Vec2>(points.begin() + static_cast<std::ptrdiff_t>(first),
                             points.begin() + static_cast<std::ptrdiff_t>(last) + 1);

  // Corners: the sharpest turns first, none within corner_window_m of a sharper one.
  const std::vector<double> s = arc_lengths(points);
  const std::vector<double> turn = turning_angles(points, half);
  std::vector<size_t> candidates;
  for (size_t i = 1; i + 1 < points.size(); ++i) {
    if (std::abs(turn[i]) > settings.corner_angle_rad && s[i] >= settings.min_segment_m &&
        s.back() - s[i] >= settings.min_segment_m) {
      candidates.push_back(i);
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [&](size_t a, size_t b) {
    return std::abs(turn[a]) > std::abs(turn[b]);
  });
  std::vector<size_t> corners;
  for (const size_t i : candidates) {
    const bool isolated = std::none_of(corners.begin(), corners.end(), [&](size_t c) {
      return std::abs(s[c] - s[i]) < settings.corner_window_m;
    });
    if (isolated) {
      corners.push_back(i);
    }
  }
  for (size_t& c : corners) {
    c = apex(points, s, c, half);
  }
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());

  size_t begin = 0;
  for (size_t k = 0; k <= corners.size(); ++k) {
    const size_t end = k < corners.size() ? corners[k] : points.size() - 1;
    const std::vector<Vec2> segment(points.begin() + static_cast<std::ptrdiff_t>(begin),
                                    points.begin() + static_cast<std::ptrdiff_t>(end) + 1);
    out.segments.push_back(thin_out(
      smooth(segment, settings.smoothing_window_m, settings.smoothing_max_m),
      settings.knot_spacing_m));
    if (k < corners.size()) {
      out.corner_turns_rad.push_back(turn[end]);
    }
    begin = end;
  }
  return out;
}

}  // namespace airpath::planning
