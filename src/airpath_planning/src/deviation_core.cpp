// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/deviation_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace airpath::planning {

namespace {
bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
}  // namespace

double polyline_length(std::span<const Vec2> points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) {
    length += norm(points[i] - points[i - 1]);
  }
  return length;
}

PolylineDistance::PolylineDistance(std::span<const Vec2> curve)
: curve_(curve.begin(), curve.end()) {
  if (curve_.empty()) {
    throw std::invalid_argument("the planned curve has no points");
  }
  Vec2 lo = curve_.front();
  Vec2 hi = curve_.front();
  for (const Vec2& p : curve_) {
    if (!finite(p)) {
      throw std::invalid_argument("the planned curve has a non-finite point");
    }
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  length_m_ = polyline_length(curve_);
  // About four segments per cell along the path keeps the candidate lists short.
  const size_t segments = std::max<size_t>(curve_.size() - 1, 1);
  cell_m_ = std::max(4.0 * length_m_ / static_cast<double>(segments), 1e-3);
  const double span = std::max(hi.x - lo.x, hi.y - lo.y);
  cell_m_ = std::max(cell_m_, span / 2048.0);  // bounded grid for sparse, far-apart points
  origin_ = lo;
  nx_ = static_cast<int>(std::floor((hi.x - lo.x) / cell_m_)) + 1;
  ny_ = static_cast<int>(std::floor((hi.y - lo.y) / cell_m_)) + 1;
  cells_.assign(static_cast<size_t>(nx_) * static_cast<size_t>(ny_), {});
  const auto cell_of = [&](double v, double o, int n) {
    return std::clamp(static_cast<int>(std::floor((v - o) / cell_m_)), 0, n - 1);
  };
  const size_t count = curve_.size() == 1 ? 1 : curve_.size() - 1;
  for (size_t i = 0; i < count; ++i) {
    const Vec2 a = curve_[i];
    const Vec2 b = curve_[std::min(i + 1, curve_.size() - 1)];
    const int x0 = cell_of(std::min(a.x, b.x), origin_.x, nx_);
    const int x1 = cell_of(std::max(a.x, b.x), origin_.x, nx_);
    const int y0 = cell_of(std::min(a.y, b.y), origin_.y, ny_);
    const int y1 = cell_of(std::max(a.y, b.y), origin_.y, ny_);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        cells_[static_cast<size_t>(y) * static_cast<size_t>(nx_) + static_cast<size_t>(x)]
          .push_back(static_cast<uint32_t>(i));
      }
    }
  }
}

double PolylineDistance::segment_distance(size_t i, Vec2 p) const {
  const Vec2 a = curve_[i];
  const Vec2 b = curve_[std::min(i + 1, curve_.size() - 1)];
  const Vec2 ab = b - a;
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  double t = 0.0;
  if (len2 > 0.0) {
    t = std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / len2, 0.0, 1.0);
  }
  return norm(p - Vec2{a.x + t * ab.x, a.y + t * ab.y});
}

double PolylineDistance::distance(Vec2 p) const {
  // Search rings of cells around p's cell until the best distance found cannot be beaten by a
  // segment in a farther ring (every segment lies in the cells its bounding box touches).
  const int cx = static_cast<int>(std::floor((p.x - origin_.x) / cell_m_));
  const int cy = static_cast<int>(std::floor((p.y - origin_.y) / cell_m_));
  double best = std::numeric_limits<double>::infinity();
  if (cx < -64 || cy < -64 || cx >= nx_ + 64 || cy >= ny_ + 64) {
    // Far outside the grid the rings would mostly be empty: check every segment.
    const size_t count = curve_.size() == 1 ? 1 : curve_.size() - 1;
    for (size_t i = 0; i < count; ++i) {
      best = std::min(best, segment_distance(i, p));
    }
    return best;
  }
  const int max_ring = std::max({nx_, ny_, std::abs(cx) + nx_, std::abs(cy) + ny_});
  for (int ring = 0; ring <= max_ring; ++ring) {
    // Any segment in ring r is at least (r - 1) cells from p.
    if (ring >= 1 && (ring - 1) * cell_m_ > best) {
      break;
    }
    for (int y = cy - ring; y <= cy + ring; ++y) {
      if (y < 0 || y >= ny_) {
        continue;
      }
      const bool edge_row = (y == cy - ring || y == cy + ring);
      for (int x = cx - ring; x <= cx + ring; x += (edge_row ? 1 : 2 * std::max(ring, 1))) {
        if (x < 0 || x >= nx_) {
          continue;
        }
        for (const uint32_t i : cells_[static_cast<size_t>(y) * static_cast<size_t>(nx_) +
                                       static_cast<size_t>(x)]) {
          best = std::min(best, segment_distance(i, p));
        }
      }
    }
  }
  return best;
}

Deviation deviation(std::span<const Vec2> curve, std::span<const Vec2> actual) {
  if (actual.empty()) {
    throw std::invalid_argument("no actual points to compare with the planned curve");
  }
  const PolylineDistance d(curve);
  Deviation out;
  double sum = 0.0;
  double sum2 = 0.0;
  for (size_t i = 0; i < actual.size(); ++i) {
    if (!finite(actual[i])) {
      throw std::invalid_argument("actual point " + std::to_string(i) + " is not finite");
    }
    const double e = d.distance(actual[i]);
    sum += e;
    sum2 += e * e;
    if (e > out.max_m) {
      out.max_m = e;
      out.max_index = i;
    }
  }
  out.samples = actual.size();
  out.mean_m = sum / static_cast<double>(actual.size());
  out.rms_m = std::sqrt(sum2 / static_cast<double>(actual.size()));
  return out;
}

}  // namespace airpath::planning
