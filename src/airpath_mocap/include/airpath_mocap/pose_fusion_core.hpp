// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_MOCAP__POSE_FUSION_CORE_HPP_
#define AIRPATH_MOCAP__POSE_FUSION_CORE_HPP_

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "airpath_mocap/frames_core.hpp"

namespace airpath::mocap {

/// One odometry sample: the robot's integrated pose in 'odom' at its measurement time.
struct OdometrySample {
  int64_t stamp_ns = 0;
  Pose2 pose;  ///< base_link in odom (heading from the gyro on a Kobuki)
  double v_m_s = 0.0;
  double w_rad_s = 0.0;
};

/// Recent odometry, so a pose can be asked for at any recent time (mocap arrives with latency,
/// odometry at its own 50 Hz).
class OdometryHistory {
 public:
  explicit OdometryHistory(double keep_s = 2.0);
  void add(const OdometrySample& s);
  /// The odometry pose at 't_ns': interpolated between samples, extrapolated from the newest
  /// with its velocities for at most 'max_extrapolation_s'; nullopt otherwise.
  std::optional<Pose2> at(int64_t t_ns, double max_extrapolation_s) const;
  const OdometrySample* latest() const { return samples_.empty() ? nullptr : &samples_.back(); }
  void clear() { samples_.clear(); }

 private:
  int64_t keep_ns_;
  std::deque<OdometrySample> samples_;
};

/// Where a pose came from (mirrors airpath::msg::PoseSource without depending on it).
enum class PoseSourceKind { kMocap, kOdometry, kFused };

/// A pose estimate of base_link in 'map'.
struct PoseEstimate {
  int64_t stamp_ns = 0;
  Pose2 pose;
  double v_m_s = 0.0;
  double w_rad_s = 0.0;
  std::array<double, 9> covariance{};  ///< row-major 3x3 over (x, y, yaw)
  PoseSourceKind source = PoseSourceKind::kFused;
};

/// Settings of the fusion (units in the names; defaults suit a Kobuki under OptiTrack).
struct PoseFilterConfig {
  Pose2 body_to_base;  ///< base_link in the rigid body's frame (calibrated mounting offset)
  /// Mocap latency the stamps do not account for: a sample stamped t was exposed at
  /// t - mocap_latency_s (calibrated; the NatNet client already subtracts what Motive reports).
  double mocap_latency_s = 0.0;
  double heading_gate_rad = 0.35;  ///< reject a mocap heading this far from the prediction
  double position_gate_m = 0.10;   ///< reject a mocap position this far from the prediction
  double mocap_sigma_m = 0.002;    ///< measurement noise of one mocap sample
  double mocap_sigma_rad = 0.01;
  double odom_sigma_m_per_m = 0.02;           ///< odometry error growth per metre driven
  double odom_sigma_rad_per_rad = 0.02;       ///< gyro error growth per radian turned
  double process_sigma_m_per_sqrt_s = 0.005;  ///< unmodelled motion (slip) per sqrt(s)
  double process_sigma_rad_per_sqrt_s = 0.005;
  double max_yaw_rate_rad_s = 4.0;    ///< without odometry: the largest believable turn rate
  double max_speed_m_s = 1.0;         ///< without odometry: the largest believable speed
  double mocap_fresh_s = 0.05;        ///< newer mocap than this makes the source 'fused'
  double max_dead_reckoning_s = 1.0;  ///< odometry-only output stops after this long
  double odometry_stale_s = 0.1;      ///< older odometry is not used to predict
  int init_samples = 3;               ///< consistent mocap samples needed to (re)initialise
  double reinit_after_s = 0.5;        ///< rejections this long in a row allow a re-initialisation
};

/// Counters of the fusion.
struct PoseFilterCounters {
  uint64_t mocap_accepted = 0;
  uint64_t rejected_heading = 0;  ///< heading flips and other jumps the gyro does not see
  uint64_t rejected_position = 0;
  uint64_t rejected_old = 0;  ///< older than the last accepted sample
  uint64_t initialisations = 0;
  uint64_t odometry_outputs = 0;  ///< dead-reckoning outputs during mocap dropouts
};

/// What happened to one mocap sample.
enum class MocapVerdict {
  kAccepted,
  kInitialising,
  kRejectedHeading,
  kRejectedPosition,
  kRejectedOld
};

/// Fuses mocap rigid-body poses (map frame) with wheel/gyro odometry (odom frame).
///
/// The estimate is kept as the correction T = map <- odom, so that pose(t) = T ⊕ odom(t):
/// odometry carries the pose between mocap samples and through dropouts, and a mocap sample
/// stamped at its exposure time is compared with the odometry of that same instant, which
/// makes the mocap latency harmless. Each accepted sample is a diagonal Kalman update of the
/// pose at its stamp (prediction = T ⊕ odom(stamp), innovation = measurement - prediction),
/// after which T is recomputed; the variances grow with the odometry travelled between
/// updates. The gate rejects a sample whose heading (or position) disagrees with the
/// prediction, i.e. whose heading change since the last accepted sample is not the gyro's:
/// a 180 deg flip is rejected whatever the quaternion sign. Without odometry the fusion passes
/// mocap through, gated by the largest believable speed and turn rate.
class PoseFilter {
 public:
  explicit PoseFilter(PoseFilterConfig config);

  /// Adds odometry; returns a dead-reckoning estimate (source odometry) when mocap has been
  /// missing for longer than mocap_fresh_s but not longer than max_dead_reckoning_s.
  std::optional<PoseEstimate> add_odometry(const OdometrySample& s);

  /// Adds a mocap pose of the rigid body (map frame) stamped 'stamp_ns' (exposed
  /// mocap_latency_s before it); on kAccepted 'out' holds the new estimate at the exposure.
  MocapVerdict add_mocap(int64_t stamp_ns, const Vec3& position_m, const Quat& orientation_xyzw,
                         PoseEstimate& out);

  /// The estimate at 't_ns' (nullopt before initialisation or without usable odometry).
  std::optional<PoseEstimate> estimate_at(int64_t t_ns) const;

  bool initialised() const { return initialised_; }
  /// base_link pose in map from a rigid body pose (offset applied, heading by atan2).
  Pose2 base_from_body(const Vec3& position_m, const Quat& orientation_xyzw) const;
  const PoseFilterCounters& counters() const { return counters_; }
  int64_t last_mocap_ns() const { return last_update_ns_; }

 private:
  struct Candidate {
    int64_t stamp_ns;
    Pose2 pose;
    std::optional<Pose2> odom;
  };
  bool consistent(const Candidate& a, const Candidate& b) const;
  MocapVerdict consider_initialisation(const Candidate& c, PoseEstimate& out);
  void initialise(const Candidate& c, PoseEstimate& out);
  /// Variances (x/y, yaw) added by the odometry motion from 'from' to 'to' over 'dt_s'.
  std::array<double, 2> process_noise(const Pose2& from, const Pose2& to, double dt_s) const;
  PoseEstimate make_estimate(int64_t stamp, const Pose2& pose, const std::array<double, 2>& var,
                             PoseSourceKind source) const;

  PoseFilterConfig config_;
  OdometryHistory odometry_;
  bool initialised_ = false;
  bool mocap_only_ = false;  // initialised without odometry
  Pose2 correction_;         // T: map <- odom
  Pose2 last_pose_;          // estimate at the last update (map)
  std::optional<Pose2> last_update_odom_;
  int64_t last_update_ns_ = 0;
  std::array<double, 2> variance_{0.0, 0.0};  // (x and y, yaw) at the last update
  std::vector<Candidate> candidates_;
  int64_t first_rejection_ns_ = -1;
  PoseFilterCounters counters_;
};

/// The odometry-only pose in 'map' for the fallback writer: odometry through the correction
/// learnt from the last fused pose it saw (so the hand-over is continuous), variances growing
/// with the distance driven since.
class OdometryAligner {
 public:
  struct Config {
    Pose2 initial_correction;  ///< map <- odom before any fused pose was seen
    double odom_sigma_m_per_m = 0.02;
    double odom_sigma_rad_per_rad = 0.02;
    double initial_sigma_m = 0.5;  ///< before alignment: the start pose is a guess
    double initial_sigma_rad = 0.5;
  };

  explicit OdometryAligner(Config config);
  /// Aligns with a fused pose (map) stamped 'stamp_ns'; false when no odometry covers it.
  bool align(int64_t stamp_ns, const Pose2& map_pose, const std::array<double, 9>& covariance);
  /// Adds odometry; returns the map pose for it.
  PoseEstimate add_odometry(const OdometrySample& s);
  bool aligned() const { return aligned_; }

 private:
  Config config_;
  OdometryHistory odometry_;
  Pose2 correction_;
  bool aligned_ = false;
  double travelled_m_ = 0.0;
  double turned_rad_ = 0.0;
  std::optional<Pose2> last_odom_;
  std::array<double, 2> base_variance_{0.0, 0.0};
};

/// Counts a stream's outages (deadline misses with no sample in between) and says when to log
/// one: one line per outage, and at most one line per 'min_interval_ns', so a flapping stream
/// cannot flood the log. An outage that begins within the interval of the last line is logged
/// at its first miss after the interval: a long outage is never hidden behind a short one.
class OutageLog {
 public:
  explicit OutageLog(int64_t min_interval_ns) : min_interval_ns_(min_interval_ns) {}
  /// 'count' deadline misses reported at 'now_ns': true when the current outage is to be
  /// logged now.
  bool missed(int64_t now_ns, uint64_t count = 1);
  /// A sample arrived: the next miss starts a new outage.
  void sample() { out_ = false; }
  uint64_t misses() const { return misses_; }
  uint64_t outages() const { return outages_; }

 private:
  int64_t min_interval_ns_;
  uint64_t misses_ = 0;
  uint64_t outages_ = 0;
  bool out_ = false;     // in an outage: missed since the last sample
  bool logged_ = false;  // the current outage has its line
  std::optional<int64_t> logged_ns_;
};

}  // namespace airpath::mocap

#endif  // AIRPATH_MOCAP__POSE_FUSION_CORE_HPP_
