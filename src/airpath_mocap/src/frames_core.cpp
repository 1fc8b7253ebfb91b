// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_mocap/frames_core.hpp"

#include <numbers>
#include <stdexcept>

namespace airpath::mocap {

AxisMap::AxisMap() = default;

AxisMap AxisMap::parse(std::string_view text) {
  AxisMap m;
  std::array<bool, 3> used{false, false, false};
  size_t axis = 0;
  size_t pos = 0;
  const std::string all(text);
  auto bad = [&](const std::string& why) {
    return std::invalid_argument(
        "axes '" + all + "': " + why +
        " (expected the source of map x,y,z, e.g. \"x,-z,y\" for Motive Y-up)");
  };
  while (pos <= text.size()) {
    const size_t comma = text.find(',', pos);
    std::string_view item =
        text.substr(pos, comma == std::string_view::npos ? text.size() - pos : comma - pos);
    while (!item.empty() && item.front() == ' ') {
      item.remove_prefix(1);
    }
    while (!item.empty() && item.back() == ' ') {
      item.remove_suffix(1);
    }
    if (axis >= 3) {
      throw bad("more than three axes");
    }
    double sign = 1.0;
    if (!item.empty() && (item.front() == '-' || item.front() == '+')) {
      sign = item.front() == '-' ? -1.0 : 1.0;
      item.remove_prefix(1);
    }
    if (item.size() != 1 || item[0] < 'x' || item[0] > 'z') {
      throw bad("'" + std::string(item) + "' is not x, y or z");
    }
    const int src = item[0] - 'x';
    if (used[static_cast<size_t>(src)]) {
      throw bad(std::string("axis ") + item[0] + " used twice");
    }
    used[static_cast<size_t>(src)] = true;
    m.source_[axis] = src;
    m.sign_[axis] = sign;
    ++axis;
    if (comma == std::string_view::npos) {
      break;
    }
    pos = comma + 1;
  }
  if (axis != 3) {
    throw bad("fewer than three axes");
  }
  // det of a signed permutation = sign(permutation) * product of signs.
  const auto& s = m.source_;
  int inversions = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      inversions += s[static_cast<size_t>(i)] > s[static_cast<size_t>(j)] ? 1 : 0;
    }
  }
  const double det = (inversions % 2 == 0 ? 1.0 : -1.0) * m.sign_[0] * m.sign_[1] * m.sign_[2];
  if (det < 0) {
    throw bad("a mirror (determinant -1), not a rotation");
  }
  return m;
}

Vec3 AxisMap::apply(const Vec3& v) const {
  return {sign_[0] * v[static_cast<size_t>(source_[0])],
          sign_[1] * v[static_cast<size_t>(source_[1])],
          sign_[2] * v[static_cast<size_t>(source_[2])]};
}

Quat AxisMap::apply(const Quat& q) const {
  const Vec3 v = apply(Vec3{q[0], q[1], q[2]});
  return {v[0], v[1], v[2], q[3]};
}

Vec3 AxisMap::invert(const Vec3& map) const {
  Vec3 out{};
  for (size_t i = 0; i < 3; ++i) {
    out[static_cast<size_t>(source_[i])] = sign_[i] * map[i];
  }
  return out;
}

Quat AxisMap::invert(const Quat& q) const {
  const Vec3 v = invert(Vec3{q[0], q[1], q[2]});
  return {v[0], v[1], v[2], q[3]};
}

std::string AxisMap::to_string() const {
  std::string s;
  for (size_t i = 0; i < 3; ++i) {
    if (i > 0) {
      s += ',';
    }
    if (sign_[i] < 0) {
      s += '-';
    }
    s += static_cast<char>('x' + source_[i]);
  }
  return s;
}

double wrap_angle(double rad) {
  double a = std::remainder(rad, 2.0 * std::numbers::pi);  // [-pi, pi]
  if (a <= -std::numbers::pi) {
    a += 2.0 * std::numbers::pi;
  }
  return a;
}

double yaw_of(const Quat& q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

Quat quat_from_yaw(double yaw_rad) {
  return {0.0, 0.0, std::sin(0.5 * yaw_rad), std::cos(0.5 * yaw_rad)};
}

Quat multiply(const Quat& a, const Quat& b) {
  return {a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
          a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
          a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
          a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]};
}

Vec3 rotate(const Quat& q, const Vec3& v) {
  const Quat p{v[0], v[1], v[2], 0.0};
  const Quat conj{-q[0], -q[1], -q[2], q[3]};
  const Quat r = multiply(multiply(q, p), conj);
  return {r[0], r[1], r[2]};
}

Quat normalized(const Quat& q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n > 0.0)) {
    return {0.0, 0.0, 0.0, 1.0};
  }
  return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m,
          wrap_angle(a.yaw_rad + b.yaw_rad)};
}

Pose2 inverse(const Pose2& a) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {-c * a.x_m - s * a.y_m, s * a.x_m - c * a.y_m, wrap_angle(-a.yaw_rad)};
}

Pose2 between(const Pose2& a, const Pose2& b) {
  return compose(inverse(a), b);
}

}  // namespace airpath::mocap
