// Copyright 2026 airpath developers. Apache-2.0.
// The online dead-time estimate on synthetic robots: the same actuator model with the true dead
// time makes the measured poses (plus mocap-like noise), the estimator starts from another.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "airpath_control/latency_core.hpp"

using airpath::control::ActuatorModel;
using airpath::control::LatencyEstimator;
using airpath::control::LatencyEstimatorSettings;
using airpath::control::MotionPredictor;
using airpath::control::Pose2;
using airpath::control::Twist;

namespace {

constexpr int64_t kTickNs = 20'000'000;  // 50 Hz commands
constexpr int64_t kPoseNs = 8'333'333;   // 120 Hz poses

// A command that keeps changing: speed steps every 2 s and a weaving yaw rate.
Twist weave(int64_t t_ns) {
  const double t = static_cast<double>(t_ns) * 1e-9;
  const double v = (static_cast<int64_t>(t / 2.0) % 2 == 0) ? 0.25 : 0.15;
  return {v, 0.8 * std::sin(2.0 * t)};
}

struct Drive {
  std::vector<double> estimate_s;  ///< after each second
  LatencyEstimator estimator;
};

// 'seconds' of driving with commands 'command(t)' on a robot whose dead time is 'truth(t)';
// the estimator starts from 'initial_s'. 'held': the robot never moves.
Drive drive(double initial_s, double (*truth)(double), double seconds,
          Twist (*command)(int64_t) = weave, bool held = false,
          const LatencyEstimatorSettings& settings = {}) {
  ActuatorModel assumed;
  assumed.latency_s = initial_s;
  Drive run{{}, LatencyEstimator(assumed, settings)};
  MotionPredictor commands(assumed, 3.0);
  MotionPredictor world(ActuatorModel{}, 60.0);  // keeps every command for the truth
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  Pose2 truth_pose;
  int64_t truth_ns = 0;
  int64_t next_pose = kPoseNs;
  for (int64_t t = 0; t <= static_cast<int64_t>(seconds * 1e9); t += kTickNs) {
    commands.record(t, command(t));
    world.record(t, command(t));
    while (next_pose <= t) {
      // The true motion over the last pose interval, with the dead time of that moment.
      ActuatorModel m;
      m.latency_s = truth(static_cast<double>(next_pose) * 1e-9);
      const int64_t times[] = {next_pose};
      Pose2 out[1];
      world.replay(m, truth_pose, truth_ns, times, out);
      if (!held) {
        truth_pose = out[0];
      }
      truth_ns = next_pose;
      run.estimator.add_pose({truth_pose.x_m + 0.0002 * noise(rng),
                              truth_pose.y_m + 0.0002 * noise(rng),
                              truth_pose.yaw_rad + 0.0005 * noise(rng)},
                             next_pose);
      next_pose += kPoseNs;
    }
    run.estimator.update(commands);
    if (t % 1'000'000'000 == 0) {
      run.estimate_s.push_back(run.estimator.latency_s());
    }
  }
  return run;
}

double real_200ms(double) { return 0.2; }
double real_100ms(double) { return 0.1; }
double drifting(double t) { return t < 12.0 ? 0.12 : 0.17; }
Twist cruise(int64_t) { return {0.2, 0.0}; }

}  // namespace

TEST(LatencyEstimator, an_uncalibrated_robot_converges_within_10_s_to_10_ms) {
  const Drive run = drive(0.1, real_200ms, 12.0);
  EXPECT_NEAR(run.estimate_s.at(10), 0.2, 0.010);
  EXPECT_NEAR(run.estimator.latency_s(), 0.2, 0.006);
  EXPECT_GT(run.estimator.updates(), 10u);
  EXPECT_DOUBLE_EQ(run.estimator.lag_s(), 0.04);  // the wheel lag keeps its configured value
}

TEST(LatencyEstimator, a_calibrated_one_stays_put_and_a_slower_start_comes_down) {
  const Drive calibrated = drive(0.1, real_100ms, 10.0);
  for (const double e : calibrated.estimate_s) {
    EXPECT_NEAR(e, 0.1, 0.005);
  }
  const Drive high = drive(0.3, real_100ms, 10.0);
  EXPECT_NEAR(high.estimator.latency_s(), 0.1, 0.01);
}

TEST(LatencyEstimator, a_drift_is_followed) {
  const Drive run = drive(0.1, drifting, 24.0);
  EXPECT_NEAR(run.estimate_s.at(11), 0.12, 0.01);
  EXPECT_NEAR(run.estimator.latency_s(), 0.17, 0.01);
}

TEST(LatencyEstimator, constant_commands_and_a_held_robot_teach_nothing) {
  const Drive constant = drive(0.1, real_200ms, 8.0, cruise);
  EXPECT_DOUBLE_EQ(constant.estimator.latency_s(), 0.1);
  EXPECT_EQ(constant.estimator.evaluations(), 0u);
  const Drive held = drive(0.1, real_200ms, 8.0, weave, true);
  EXPECT_DOUBLE_EQ(held.estimator.latency_s(), 0.1);
  EXPECT_EQ(held.estimator.updates(), 0u);
}

TEST(LatencyEstimator, the_estimate_stays_within_its_bounds) {
  ActuatorModel m;
  m.latency_s = 0.9;
  LatencyEstimatorSettings s;
  EXPECT_DOUBLE_EQ(LatencyEstimator(m, s).latency_s(), 0.5);  // clamped to latency_max_s
  s.max_latency_s = 0.01;  // below the minimum
  EXPECT_THROW(LatencyEstimator(m, s), std::invalid_argument);
  // A robot slower than the upper bound: the estimate ends at the bound, not beyond.
  s = {};
  s.max_latency_s = 0.15;
  const Drive run = drive(0.1, real_200ms, 8.0, weave, false, s);
  EXPECT_LE(run.estimator.latency_s(), 0.15);
  EXPECT_GT(run.estimator.latency_s(), 0.145);
}

TEST(MotionPredictor, replay_with_the_own_model_matches_predict) {
  MotionPredictor p(ActuatorModel{}, 3.0);
  for (int64_t t = 0; t <= 2'000'000'000; t += kTickNs) {
    p.record(t, weave(t));
  }
  const Pose2 start{0.1, -0.2, 0.3};
  const std::vector<int64_t> times{1'100'000'000, 1'433'000'000, 1'900'000'000};
  std::vector<Pose2> out(times.size());
  p.replay(p.model(), start, 1'000'000'000, times, out);
  for (size_t i = 0; i < times.size(); ++i) {
    const Pose2 q = p.predict(start, 1'000'000'000, times[i]);
    EXPECT_NEAR(out[i].x_m, q.x_m, 1e-6) << i;
    EXPECT_NEAR(out[i].y_m, q.y_m, 1e-6) << i;
    EXPECT_NEAR(std::remainder(out[i].yaw_rad - q.yaw_rad, 2.0 * std::numbers::pi), 0.0, 1e-6) << i;
  }
  const Twist spread = p.command_spread(0, 2'000'000'000);
  EXPECT_NEAR(spread.v_m_s, 0.1, 1e-12);
  EXPECT_NEAR(spread.w_rad_s, 0.8 * (1.0 - std::sin(4.0)), 0.01);  // sin(2t), t in [0, 2]
}
