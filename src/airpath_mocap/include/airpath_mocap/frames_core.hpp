// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_MOCAP__FRAMES_CORE_HPP_
#define AIRPATH_MOCAP__FRAMES_CORE_HPP_

#include <array>
#include <cmath>
#include <string>
#include <string_view>

/// Frames and planar geometry of the mocap boundary.
///
/// Frames (DESIGN.md "Frames and units"): 'motive' is Motive's streaming frame (right-handed,
/// Y up by default since Motive 1.7); 'map' is the floor, Z up, same origin; 'base_link' is the
/// robot centre. The Motive -> map conversion happens exactly once, in the NatNet client.
namespace airpath::mocap {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // x, y, z, w

/// A proper rotation that is a signed permutation of the axes: map = M * motive.
///
/// Written as the source of each map axis, e.g. "x,-z,y" (the default, Motive Y-up): map x =
/// motive x, map y = -motive z, map z = motive y, the +90 deg rotation about X used by
/// ros-drivers/mocap_optitrack for Motive >= 2.0 (natnet.md §5). "x,y,z" for a Motive set to
/// stream Z up. Because M is a rotation (det +1), a quaternion's vector part maps like a
/// position and its scalar part stays.
class AxisMap {
 public:
  /// The default Y-up -> Z-up map.
  AxisMap();
  /// Parses "x,-z,y"-style text; throws std::invalid_argument naming the problem (not three
  /// axes, an axis used twice, or a mirror with det -1, which no quaternion can express).
  static AxisMap parse(std::string_view text);

  Vec3 apply(const Vec3& motive) const;
  Quat apply(const Quat& motive_xyzw) const;
  /// map -> motive (the simulator's direction).
  Vec3 invert(const Vec3& map) const;
  Quat invert(const Quat& map_xyzw) const;
  std::string to_string() const;

 private:
  std::array<int, 3> source_{0, 2, 1};  // motive axis feeding map axis i
  std::array<double, 3> sign_{1, -1, 1};
};

/// Wraps an angle to (-pi, pi].
double wrap_angle(double rad);

/// Yaw about +Z of the Z-up quaternion 'q' (x, y, z, w), by atan2: no quadrant ambiguity, and
/// q and -q give the same yaw (both products in the formula flip sign together).
double yaw_of(const Quat& q);

/// The quaternion of a rotation by 'yaw_rad' about +Z.
Quat quat_from_yaw(double yaw_rad);

/// Hamilton product a * b (apply b, then a).
Quat multiply(const Quat& a, const Quat& b);
/// Rotates 'v' by the unit quaternion 'q'.
Vec3 rotate(const Quat& q, const Vec3& v);
/// 'q' scaled to unit length (identity for a zero quaternion).
Quat normalized(const Quat& q);

/// A planar pose: position (m) and heading (rad, CCW from +X) of a frame in a parent frame.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// a ⊕ b: 'b' (given in frame 'a') expressed in a's parent.
Pose2 compose(const Pose2& a, const Pose2& b);
/// The inverse transform of 'a'.
Pose2 inverse(const Pose2& a);
/// a⁻¹ ⊕ b: 'b' expressed in frame 'a' (both given in the same parent).
Pose2 between(const Pose2& a, const Pose2& b);

}  // namespace airpath::mocap

#endif  // AIRPATH_MOCAP__FRAMES_CORE_HPP_
