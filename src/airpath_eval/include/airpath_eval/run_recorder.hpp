// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_EVAL__RUN_RECORDER_HPP_
#define AIRPATH_EVAL__RUN_RECORDER_HPP_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "airpath_eval/evaluator_core.hpp"

namespace airpath::eval {

/// What the follower reported (FollowerStatus without DDS types).
struct FollowerUpdate {
  enum class State { kIdle, kFollowing, kFinished, kStopped };
  State state = State::kIdle;
  uint32_t trajectory_id = 0;  ///< 0: none (idle, or follow mode)
  std::string controller;
  std::string reason;
  Settings settings;
  int64_t stamp_ns = 0;        ///< header stamp, clock ns
};

/// Cuts the stream of follower states and poses into runs.
///
/// A run of trajectory T starts with the first FOLLOWING status for T (its stamp is the start)
/// and takes every pose that arrives from then on, stamped at or after the start, until the
/// run is closed. FINISHED or STOPPED for T ends the run (its stamp is the end; finished or
/// not, the reason) and starts the settle time, during which poses are still taken; the
/// owner closes the run when the settle time is over (close()), or when it times out or shuts
/// down first (abort()). FOLLOWING for another trajectory closes the run at once.
/// Repeated FOLLOWING for T, statuses of trajectory 0 and ends without a run are ignored.
/// The planned samples (and the plan's fidelity) are those of the newest trajectory T seen,
/// before or after FOLLOWING.
/// Plain class, no clock: the stamps come with the calls.
class RunRecorder {
 public:
  /// What a status did.
  struct StatusEffect {
    std::optional<RunData> closed;  ///< a run closed by FOLLOWING for another trajectory
    bool started = false;           ///< a new run started (arm the timeout)
    bool ended = false;             ///< the run ended (disarm the timeout, start settling)
  };

  /// 'actual_source' goes into every run ("ground_truth" or "pose").
  explicit RunRecorder(std::string actual_source);

  /// A trajectory from the planner (map frame; corners marked) and its fidelity.
  void on_trajectory(uint32_t trajectory_id, std::vector<PlannedSample> planned,
                     PlanFidelity fidelity = {});
  /// A follower status.
  StatusEffect on_status(const FollowerUpdate& update);
  /// A pose of the robot; ignored outside a run, before the run's start or if not finite.
  /// Returns whether it was recorded.
  bool on_pose(int64_t stamp_ns, double x_m, double y_m, double yaw_rad, uint32_t source);
  /// A pose of the follower's own estimate beside the actual one (RunData::measured), taken
  /// like on_pose().
  bool on_measured_pose(int64_t stamp_ns, double x_m, double y_m, double yaw_rad,
                        uint32_t source);

  /// A run is open (following or settling).
  bool recording() const noexcept { return run_.has_value(); }
  /// The open run has ended and is settling.
  bool settling() const noexcept { return run_ && run_->finished.has_value(); }
  /// Trajectory of the open run (0 if none).
  uint32_t trajectory_id() const noexcept { return run_ ? run_->trajectory_id : 0; }

  /// Closes the open run (after the settle time) and returns it; none if no run is open.
  std::optional<RunData> close();
  /// Closes the open run as not finished with 'reason' at 'now_ns' unless it has already ended
  /// (then it keeps its own end); none if no run is open.
  std::optional<RunData> abort(int64_t now_ns, const std::string& reason);

 private:
  bool record(std::vector<ActualSample> RunData::*series, int64_t stamp_ns, double x_m,
              double y_m, double yaw_rad, uint32_t source);

  std::string actual_source_;
  uint32_t latest_trajectory_id_ = 0;
  uint32_t closed_trajectory_id_ = 0;  ///< the last run closed: its FOLLOWING repeats are stale
  std::vector<PlannedSample> latest_planned_;
  PlanFidelity latest_fidelity_;
  std::optional<RunData> run_;
};

}  // namespace airpath::eval

#endif  // AIRPATH_EVAL__RUN_RECORDER_HPP_
