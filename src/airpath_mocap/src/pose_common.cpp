// Copyright 2026 airpath developers. Apache-2.0.
#include "pose_common.hpp"

namespace airpath::mocap::internal {

std::unique_ptr<core::Writer<msg::Pose2D>> create_pose_writer(core::Context& ctx,
                                                              int32_t default_strength) {
  core::QosSpec q = ctx.qos("robot/pose", "pose");
  if (q.ownership_strength == 0) {
    q.ownership_strength = default_strength;
  }
  return std::make_unique<core::Writer<msg::Pose2D>>(ctx.participant(), ctx.topic("robot/pose"), q,
                                                     &ctx.clock());
}

OdometrySample odometry_sample(const msg::Odometry& o) {
  // A Kobuki driver integrates with the gyro heading (kobuki.md, use_imu_heading), which the
  // flip gate relies on.
  return OdometrySample{o.header.stamp_ns, Pose2{o.x_m, o.y_m, o.yaw_rad}, o.v_m_s, o.w_rad_s};
}

msg::Pose2D to_pose2d(const PoseEstimate& e, uint32_t robot_id) {
  msg::Pose2D p{};
  p.header.stamp_ns = e.stamp_ns;
  p.header.frame_id = const_cast<char*>("map");
  p.robot_id = robot_id;
  p.x_m = e.pose.x_m;
  p.y_m = e.pose.y_m;
  p.yaw_rad = e.pose.yaw_rad;
  p.v_m_s = e.v_m_s;
  p.w_rad_s = e.w_rad_s;
  for (size_t i = 0; i < 9; ++i) {
    p.covariance[i] = e.covariance[i];
  }
  switch (e.source) {
    case PoseSourceKind::kMocap:
      p.source = airpath_msg_POSE_SOURCE_MOCAP;
      break;
    case PoseSourceKind::kOdometry:
      p.source = airpath_msg_POSE_SOURCE_ODOMETRY;
      break;
    case PoseSourceKind::kFused:
      p.source = airpath_msg_POSE_SOURCE_FUSED;
      break;
  }
  return p;
}

const char* source_name(PoseSourceKind k) {
  switch (k) {
    case PoseSourceKind::kMocap:
      return "mocap";
    case PoseSourceKind::kOdometry:
      return "odometry";
    case PoseSourceKind::kFused:
      return "fused";
  }
  return "unknown";
}

}  // namespace airpath::mocap::internal
