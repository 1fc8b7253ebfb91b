// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_eval/run_recorder.hpp"

#include <cmath>
#include <utility>

namespace airpath::eval {

RunRecorder::RunRecorder(std::string actual_source) : actual_source_(std::move(actual_source)) {}

void RunRecorder::on_trajectory(uint32_t trajectory_id, std::vector<PlannedSample> planned,
                                PlanFidelity fidelity) {
  latest_trajectory_id_ = trajectory_id;
  latest_planned_ = std::move(planned);
  latest_fidelity_ = fidelity;
  // The latched trajectory may reach a late evaluator after the follower's FOLLOWING status.
  if (run_ && run_->trajectory_id == trajectory_id) {
    run_->planned = latest_planned_;
    run_->fidelity = latest_fidelity_;
  }
}

RunRecorder::StatusEffect RunRecorder::on_status(const FollowerUpdate& u) {
  using State = FollowerUpdate::State;
  StatusEffect effect;
  if (u.trajectory_id == 0) {
    return effect;  // idle, or follow mode: no planned curve to compare with
  }
  if (u.state == State::kFollowing) {
    if (run_ && run_->trajectory_id == u.trajectory_id) {
      if (!run_->finished) {
        run_->controller = u.controller;  // the periodic repeat; settings may have been filled
        run_->settings = u.settings;
      }
      return effect;
    }
    if (u.trajectory_id == closed_trajectory_id_) {
      return effect;  // the heartbeat of a run already written (e.g. after a timeout)
    }
    effect.closed = close();
    RunData run;
    run.trajectory_id = u.trajectory_id;
    run.controller = u.controller;
    run.settings = u.settings;
    run.actual_source = actual_source_;
    run.start_ns = u.stamp_ns;
    if (latest_trajectory_id_ == u.trajectory_id) {
      run.planned = latest_planned_;
      run.fidelity = latest_fidelity_;
    }
    run_ = std::move(run);
    effect.started = true;
    return effect;
  }
  if ((u.state == State::kFinished || u.state == State::kStopped) && run_ &&
      run_->trajectory_id == u.trajectory_id && !run_->finished) {
    run_->finished = u.state == State::kFinished;
    run_->reason = u.reason;
    run_->end_ns = u.stamp_ns;
    if (!u.controller.empty()) {
      run_->controller = u.controller;
    }
    if (!u.settings.empty()) {
      run_->settings = u.settings;
    }
    effect.ended = true;
  }
  return effect;
}

bool RunRecorder::on_pose(int64_t stamp_ns, double x_m, double y_m, double yaw_rad,
                          uint32_t source) {
  return record(&RunData::actual, stamp_ns, x_m, y_m, yaw_rad, source);
}

bool RunRecorder::on_measured_pose(int64_t stamp_ns, double x_m, double y_m, double yaw_rad,
                                   uint32_t source) {
  return record(&RunData::measured, stamp_ns, x_m, y_m, yaw_rad, source);
}

bool RunRecorder::record(std::vector<ActualSample> RunData::*series, int64_t stamp_ns,
                         double x_m, double y_m, double yaw_rad, uint32_t source) {
  if (!run_ || stamp_ns < run_->start_ns || !std::isfinite(x_m) || !std::isfinite(y_m)) {
    return false;
  }
  std::vector<ActualSample>& samples = (*run_).*series;
  const double t_s = static_cast<double>(stamp_ns - run_->start_ns) * 1e-9;
  if (!samples.empty() && t_s <= samples.back().t_s) {
    return false;  // the same pose again (or out of order)
  }
  samples.push_back({t_s, x_m, y_m, yaw_rad, source});
  return true;
}

std::optional<RunData> RunRecorder::close() {
  std::optional<RunData> out = std::move(run_);
  run_.reset();
  if (out) {
    closed_trajectory_id_ = out->trajectory_id;
  }
  return out;
}

std::optional<RunData> RunRecorder::abort(int64_t now_ns, const std::string& reason) {
  if (run_ && !run_->finished) {
    run_->finished = false;
    run_->reason = reason;
    run_->end_ns = now_ns;
  }
  return close();
}

}  // namespace airpath::eval
