// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_MOCAP__POSE_COMMON_HPP_
#define AIRPATH_MOCAP__POSE_COMMON_HPP_

#include <memory>

#include "airpath_core/component.hpp"
#include "airpath_mocap/pose_fusion_core.hpp"

namespace airpath::mocap::internal {

/// Ownership strengths on `robot/pose` (DESIGN.md "Topics"): the fused pose outranks the
/// odometry-only one. A deploy's `ownership_strength` override wins over these.
inline constexpr int32_t kFusedPoseStrength = 20;
inline constexpr int32_t kOdometryPoseStrength = 10;

/// The `robot/pose` writer with the `pose` profile (plus the deploy's overrides) and
/// 'default_strength' unless the deploy set a strength.
std::unique_ptr<core::Writer<msg::Pose2D>> create_pose_writer(core::Context& ctx,
                                                              int32_t default_strength);

OdometrySample odometry_sample(const msg::Odometry& o);
msg::Pose2D to_pose2d(const PoseEstimate& e, uint32_t robot_id);
const char* source_name(PoseSourceKind k);

}  // namespace airpath::mocap::internal

#endif  // AIRPATH_MOCAP__POSE_COMMON_HPP_
