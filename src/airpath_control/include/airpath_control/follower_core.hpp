// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CONTROL__FOLLOWER_CORE_HPP_
#define AIRPATH_CONTROL__FOLLOWER_CORE_HPP_

#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "airpath_control/controller_core.hpp"
#include "airpath_control/follow_core.hpp"
#include "airpath_control/latency_core.hpp"
#include "airpath_control/motion_core.hpp"

namespace airpath::control {

/// What the follower is doing (airpath::msg::FollowerState).
enum class FollowerState {
  kIdle,       ///< no trajectory (or target) yet, or waiting for a fresh pose
  kFollowing,  ///< driving the trajectory (or after the target)
  kFinished,   ///< reached the end of the trajectory and stopped
  kStopped,    ///< stopped on a fault; reason() says which
};

const char* to_string(FollowerState s) noexcept;

/// Everything the follower core needs; the component's Config maps onto it.
struct FollowerSettings {
  std::string controller = "pure_pursuit";  ///< seed_arc, pure_pursuit or tracking
  bool follow_mode = false;             ///< follow a moving target instead of a trajectory
  double rate_hz = 50.0;                ///< tick rate (the component's timer)
  bool predict = true;                  ///< control from the pose predicted over the latency
  ActuatorModel actuator;               ///< latency, wheel lag and firmware limits to predict
  /// Estimate the dead time online from the commands and the measured poses (LatencyEstimator)
  /// and predict with the estimate, starting from actuator.latency_s, within adapt's bounds.
  bool adapt_latency = true;
  LatencyEstimatorSettings adapt;
  double pose_timeout_s = 0.2;          ///< no pose newer than this: zero command (IDLE)
  /// Stale for this much longer than pose_timeout_s: STOPPED ("pose lost"); a new trajectory
  /// starts again.
  double pose_lost_s = 1.0;
  double goal_tolerance_m = 0.002;      ///< stop once the predicted resting point is this close
  /// At the end of the reference for this long without reaching the goal: FINISHED anyway,
  /// with the reason "goal not reached".
  double goal_timeout_s = 10.0;
  /// A 50 Hz law starts with a turn in place when the robot's heading is this far from the
  /// path's first tangent (0: never). The planner anchors the drawing at the robot but the
  /// stroke's first direction is the person's, so the start often points elsewhere; turning
  /// first keeps the start on the curve instead of cutting a loop into it.
  double align_heading_rad = 0.05;
  double align_w_max_rad_s = 1.5;       ///< yaw rate of that turn
  /// Yaw rate of the turn in place at a planned corner (the 50 Hz laws with prediction): the
  /// planner's turn (curvature_margin 0.8 of pi rad/s, airpath_planning turn_in_place_s), braked
  /// at 2/3 of the yaw braking limit (the plan's 0.8 x 3.5 rad/s^2) and proportional near the
  /// heading at kCornerTurnGain1S. Without prediction (seed_arc, predict off) a corner is turned
  /// as the start is (align_w_max_rad_s).
  double corner_w_max_rad_s = 0.8 * std::numbers::pi;
  /// Path mode: poses from odometry alone (mocap lost) for longer than this: a controlled stop
  /// (braking within the limits, the reference paused, IDLE "dead reckoning") until mocap
  /// returns, when it goes on (0: drive on odometry as long as it lasts). Odometry drifts
  /// a few mm per metre; a short dropout is bridged, a long one is not driven blind.
  double dead_reckoning_max_s = 1.0;
  /// Path mode: a pose this far (plus half the predicted travel) from where the commands sent
  /// since the last pose should have taken the robot (the latency predictor's model, for gaps
  /// up to 1.5 s; beyond, from where the speed limits allow): STOPPED ("pose jumped"). A restarted robot process
  /// starts its odometry (in simulation, the world) from zero, a mislabelled rigid body flips;
  /// driving on from either would be driving blind (0: off).
  double pose_jump_m = 0.1;
  double pose_jump_rad = 0.5;  ///< the same for the heading, rad (0: off)
  /// Path mode: FOLLOWING (and not yet at the path's end) without progress of the measured
  /// pose along the path of more than kStallProgressM for this long (plus the time the plan
  /// itself takes for those kStallProgressM: a planned crawl is no stall): STOPPED ("stalled:
  /// no progress for N s at M of L m"), so that no run ends in a spin (0: off).
  double stall_timeout_s = 5.0;
  MotionLimits limits;
  ControllerParams params;
  FollowParams follow;

  /// Throws std::invalid_argument naming the first bad setting.
  void validate() const;
};

/// The path follower without DDS: trajectories, poses, safety inputs and the clock in,
/// one velocity command per tick out.
///
/// States: IDLE (no trajectory, or no fresh pose) -> FOLLOWING -> FINISHED, or STOPPED with a
/// reason. The command is zero in every state but FOLLOWING, and the limiter's output (speed
/// and acceleration limits at the tick rate) while following. A new trajectory replaces the old
/// one at once. Bumper, cliff or wheel drop: STOPPED and zero until the next trajectory (the
/// input must be clear by then). No pose newer than pose_timeout_s: zero and IDLE ("stale
/// pose"), FOLLOWING again (the reference clock paused) when poses return; stale for
/// pose_lost_s more: STOPPED ("pose lost") in path mode. Before the first pose: IDLE ("no
/// pose") however long. A pose that jumped (pose_jump_m, pose_jump_rad): STOPPED ("pose
/// jumped by N mm"). Follow mode only idles on a lost pose, and leaves a safety stop once
/// the inputs are clear. A 50 Hz law first turns in place (on the predicted heading) when the
/// robot points more than align_heading_rad away from the path. At the end of the path the
/// command ramps down within the deceleration limits once the predicted resting point is
/// within goal_tolerance_m of the goal or past it, then FINISHED. With adapt_latency the
/// dead time predicted over is estimated online (LatencyEstimator). No progress of the measured
/// pose along the path for stall_timeout_s: STOPPED ("stalled: ..."). A new gesture while
/// driving: the trajectory is dropped and the robot brakes to rest, IDLE ("new gesture").
/// Planned corners: the path is followed piece by piece (split_at_corners()); at each corner
/// the robot stops at the corner point (the goal logic of the end), turns in place to the next
/// piece's heading (the turn of the start, whatever align_heading_rad, also for seed_arc) and
/// goes on, FOLLOWING with the reason "corner K of N" meanwhile; the stall clock waits.
class FollowerCore {
 public:
  /// Throws std::invalid_argument if 'settings' do not validate.
  explicit FollowerCore(FollowerSettings settings);

  /// Progress along the path that counts as progress for stall_timeout_s, m.
  static constexpr double kStallProgressM = 0.005;
  /// Gain of a corner's turn near the heading, 1/s (the start's turn: 3 1/s, which took 2.5 s
  /// for 90 deg against the plan's 1.5 s; on the predicted heading the dead time is covered).
  static constexpr double kCornerTurnGain1S = 8.0;

  /// Starts following 'samples' (`map`) at once; throws std::invalid_argument for a trajectory
  /// that cannot be followed, or corners that do not fit it (split_at_corners(); the follower
  /// is left as it was). 'stroke_id': the gesture it was planned from, if known (on_gesture()
  /// of that stroke then leaves it alone). 'corners': planned stops with a turn in place
  /// (empty: one smooth path); their turn_rad and turn_s are the plan's, the follower turns to
  /// the next piece's first heading at its own rate.
  void set_trajectory(std::vector<TrajectorySample> samples, uint32_t trajectory_id,
                      std::optional<uint32_t> stroke_id = std::nullopt,
                      std::vector<planning::TrajectoryCorner> corners = {});
  /// A finished gesture 'stroke_id' (path mode): a new stroke while a trajectory is being
  /// driven (FOLLOWING, or IDLE waiting for poses) drops that trajectory and brakes to rest
  /// within the limits, IDLE ("new gesture"); the planner anchors the new path at the rest
  /// pose. The stroke the current trajectory came from, and a repeat of the last stroke (a
  /// latched sample delivered again), change nothing.
  void on_gesture(uint32_t stroke_id);
  /// A pose of the robot at 'stamp_ns'; 'dead_reckoned' when it comes from odometry alone.
  void on_pose(const Pose2& pose, int64_t stamp_ns, bool dead_reckoned = false);
  /// A position of the target (follow mode) at 'stamp_ns'.
  void on_target(Vec2 position, int64_t stamp_ns);
  /// The robot's safety inputs; any set stops the follower.
  void on_safety(bool bumper, bool cliff, bool wheel_drop);
  /// Stops with 'reason' (e.g. the component is deactivated).
  void stop(const std::string& reason);

  /// The command to send at 'now_ns'.
  Twist tick(int64_t now_ns);

  FollowerState state() const noexcept { return state_; }
  const std::string& reason() const noexcept { return reason_; }
  uint32_t trajectory_id() const noexcept { return trajectory_id_; }
  /// Arc length reached along the whole trajectory (across its corners).
  double progress_m() const noexcept { return progress_m_; }
  /// Corners of the current trajectory the follower stops at (pieces - 1), and how many of
  /// them it has passed (stopped at and turned).
  size_t corner_count() const noexcept { return segments_.empty() ? 0 : segments_.size() - 1; }
  size_t corners_passed() const noexcept { return segment_; }
  /// Distance from the newest pose to the trajectory's end (or, following, to the target).
  double goal_distance_m() const noexcept { return goal_distance_m_; }
  /// Increments on every change of state or reason.
  uint64_t changes() const noexcept { return changes_; }
  /// "follow" in follow mode, else the controller's name.
  std::string controller_name() const;
  /// The controller's and the follower's parameters.
  Settings settings() const;
  const FollowerSettings& config() const noexcept { return settings_; }
  /// The pose the last tick controlled from (predicted or measured).
  const Pose2& control_pose() const noexcept { return control_pose_; }
  /// The dead time and wheel lag the prediction uses (the online estimate with adapt_latency).
  double latency_estimate_s() const noexcept { return predictor_.model().latency_s; }
  double wheel_lag_estimate_s() const noexcept { return predictor_.model().lag_s; }
  /// The estimator (nullopt without adapt_latency).
  const std::optional<LatencyEstimator>& latency_estimator() const noexcept { return estimator_; }

 private:
  void set_state(FollowerState s, std::string reason);
  Twist zero(int64_t now_ns);
  Twist path_tick(int64_t now_ns, double dt_s);
  Twist follow_tick(int64_t now_ns, double dt_s);
  /// The turn in place before a trajectory, while one is needed; nullopt once aligned.
  std::optional<Twist> align_tick(double dt_s);
  bool goal_reached(int64_t now_ns) const;
  /// How far ahead the pose is predicted: latency plus wheel lag.
  int64_t horizon_ns() const;
  /// The piece of the trajectory being followed.
  const TrajectoryRef& ref() const noexcept { return segments_[segment_].ref; }
  /// The reason while following: "corner K of N" while stopping and turning at a corner.
  std::string following_reason() const;

  FollowerSettings settings_;
  std::unique_ptr<Controller> controller_;
  std::vector<PathSegment> segments_;  ///< the trajectory's pieces (empty: none)
  size_t segment_ = 0;                 ///< the piece being followed
  CommandLimiter limiter_;
  MotionPredictor predictor_;
  std::optional<LatencyEstimator> estimator_;
  TargetEstimator target_;

  FollowerState state_ = FollowerState::kIdle;
  std::string reason_;
  uint64_t changes_ = 0;
  uint32_t trajectory_id_ = 0;
  std::optional<uint32_t> stroke_id_;        ///< the gesture of the current trajectory
  std::optional<uint32_t> last_gesture_;     ///< the newest stroke_id seen
  bool braking_ = false;       ///< braking to rest after a new gesture (no trajectory)
  bool started_ = false;       ///< the controller has started on the current trajectory
  bool aligning_ = false;      ///< turning in place to the path's first heading
  bool stopping_ = false;      ///< ramping down at the goal (or at the piece's corner)
  std::string finish_reason_;  ///< why FINISHED ("goal not reached"), empty at the goal
  bool safety_ = false;        ///< a safety input is set
  std::optional<Pose2> pose_;
  int64_t pose_ns_ = 0;
  int64_t last_tick_ns_ = -1;
  int64_t stale_since_ns_ = -1;
  int64_t dead_reckoning_since_ns_ = -1;  ///< stamp of the first pose of odometry alone
  double at_end_s_ = 0.0;
  double stall_s_ = 0.0;           ///< following without progress for this long
  double stall_progress_m_ = 0.0;  ///< progress when the stall clock last restarted
  double stall_at_m_ = 0.0;        ///< the measured pose's furthest place on the path
  double progress_m_ = 0.0;
  double goal_distance_m_ = 0.0;
  Pose2 control_pose_;
};

}  // namespace airpath::control

#endif  // AIRPATH_CONTROL__FOLLOWER_CORE_HPP_
