// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <string>

#include "airpath_eval/run_recorder.hpp"
#include "eval_test_util.hpp"

using airpath::eval::FollowerUpdate;
using airpath::eval::RunData;
using airpath::eval::RunRecorder;
using airpath::eval::test::straight_plan;
using State = airpath::eval::FollowerUpdate::State;

namespace {

constexpr int64_t kSecond = 1'000'000'000;
constexpr int64_t kStart = 100 * kSecond;

FollowerUpdate status(State state, uint32_t id, int64_t stamp_ns, const std::string& reason = "") {
  FollowerUpdate u;
  u.state = state;
  u.trajectory_id = id;
  u.controller = "tracking";
  u.reason = reason;
  u.settings = {{"rate_hz", "50"}};
  u.stamp_ns = stamp_ns;
  return u;
}

// Poses every 20 ms from 'from_ns' to 'to_ns' (inclusive) at y = 1 mm; returns how many the
// recorder took.
int poses(RunRecorder& r, int64_t from_ns, int64_t to_ns) {
  int taken = 0;
  for (int64_t t = from_ns; t <= to_ns; t += 20'000'000) {
    taken += r.on_pose(t, static_cast<double>(t - kStart) * 1e-9 * 0.2, 0.001, 0.0, 4) ? 1 : 0;
  }
  return taken;
}

}  // namespace

// FOLLOWING to FINISHED plus the settle time: the poses in between, relative to the start.
TEST(RunRecorder, records_from_following_until_closed) {
  RunRecorder r("ground_truth");
  r.on_trajectory(3, straight_plan());
  EXPECT_EQ(poses(r, kStart - kSecond, kStart - 1), 0);  // before any run
  const auto started = r.on_status(status(State::kFollowing, 3, kStart));
  EXPECT_TRUE(started.started);
  EXPECT_FALSE(started.closed);
  EXPECT_TRUE(r.recording());
  EXPECT_EQ(poses(r, kStart - 40'000'000, kStart - 1), 0);  // stamped before the start
  EXPECT_EQ(poses(r, kStart, kStart + 2 * kSecond), 101);   // 0 .. 2 s every 20 ms
  // The 1 Hz repeat of FOLLOWING changes nothing.
  EXPECT_FALSE(r.on_status(status(State::kFollowing, 3, kStart + kSecond)).started);
  const auto ended = r.on_status(status(State::kFinished, 3, kStart + 2 * kSecond));
  EXPECT_TRUE(ended.ended);
  EXPECT_TRUE(r.settling());
  EXPECT_EQ(poses(r, kStart + 2 * kSecond + 20'000'000, kStart + 2 * kSecond + 500'000'000), 25);
  const auto run = r.close();
  ASSERT_TRUE(run);
  EXPECT_FALSE(r.recording());
  EXPECT_EQ(run->trajectory_id, 3u);
  EXPECT_EQ(run->controller, "tracking");
  EXPECT_EQ(run->actual_source, "ground_truth");
  ASSERT_TRUE(run->finished);
  EXPECT_TRUE(*run->finished);
  EXPECT_EQ(run->start_ns, kStart);
  EXPECT_EQ(run->end_ns, kStart + 2 * kSecond);
  EXPECT_EQ(run->planned.size(), 201u);
  ASSERT_EQ(run->actual.size(), 126u);
  EXPECT_EQ(run->actual.front().t_s, 0.0);
  EXPECT_NEAR(run->actual.back().t_s, 2.5, 1e-12);
  EXPECT_EQ(run->actual.back().source, 4u);
  EXPECT_EQ(poses(r, kStart + 3 * kSecond, kStart + 4 * kSecond), 0);  // after the run
}

// The same pose twice (a re-read) is taken once; non-finite poses are dropped.
TEST(RunRecorder, drops_repeated_and_non_finite_poses) {
  RunRecorder r("pose");
  r.on_status(status(State::kFollowing, 1, kStart));
  EXPECT_TRUE(r.on_pose(kStart + 10, 0.0, 0.0, 0.0, 3));
  EXPECT_FALSE(r.on_pose(kStart + 10, 0.0, 0.0, 0.0, 3));
  EXPECT_FALSE(r.on_pose(kStart + 20, std::nan(""), 0.0, 0.0, 3));
  EXPECT_EQ(r.close()->actual.size(), 1u);
}

// A stop on a fault ends the run as not finished with the follower's reason.
TEST(RunRecorder, ends_a_stopped_run_with_its_reason) {
  RunRecorder r("ground_truth");
  r.on_trajectory(2, straight_plan());
  r.on_status(status(State::kFollowing, 2, kStart));
  EXPECT_TRUE(r.on_status(status(State::kStopped, 2, kStart + kSecond, "bumper")).ended);
  // Further end statuses (the 1 Hz repeat) do not end it again.
  EXPECT_FALSE(r.on_status(status(State::kStopped, 2, kStart + 2 * kSecond, "bumper")).ended);
  const auto run = r.close();
  ASSERT_TRUE(run && run->finished);
  EXPECT_FALSE(*run->finished);
  EXPECT_EQ(run->reason, "bumper");
  EXPECT_EQ(run->end_ns, kStart + kSecond);
}

// The trajectory may come after FOLLOWING (a late, latched delivery); another trajectory's
// samples are never used.
TEST(RunRecorder, takes_the_plan_of_its_own_trajectory_whenever_it_arrives) {
  RunRecorder r("ground_truth");
  r.on_trajectory(1, straight_plan(0.5));
  r.on_status(status(State::kFollowing, 2, kStart));
  r.on_trajectory(2, straight_plan(2.0));
  r.on_trajectory(3, straight_plan(0.25));  // the next one, planned during the run
  const auto run = r.close();
  ASSERT_TRUE(run);
  EXPECT_EQ(run->planned.size(), 401u);  // 2 m every 5 mm
}

// The plan's fidelity goes with its samples into the run, whether it comes before FOLLOWING
// or after; a plan without one leaves it unknown.
TEST(RunRecorder, takes_the_fidelity_with_the_plan) {
  RunRecorder r("ground_truth");
  r.on_trajectory(1, straight_plan(), {0.5, 1.5});
  r.on_status(status(State::kFollowing, 1, kStart));
  auto run = r.close();
  ASSERT_TRUE(run && run->fidelity.rms_mm && run->fidelity.max_mm);
  EXPECT_EQ(*run->fidelity.rms_mm, 0.5);
  EXPECT_EQ(*run->fidelity.max_mm, 1.5);
  r.on_status(status(State::kFollowing, 2, kStart));
  r.on_trajectory(2, straight_plan(), {0.25, 0.75});  // late, latched
  r.on_trajectory(3, straight_plan());                // the next plan: not this run's
  run = r.close();
  ASSERT_TRUE(run && run->fidelity.max_mm);
  EXPECT_EQ(*run->fidelity.max_mm, 0.75);
  r.on_status(status(State::kFollowing, 3, kStart));
  run = r.close();
  ASSERT_TRUE(run);
  EXPECT_FALSE(run->fidelity.rms_mm || run->fidelity.max_mm);
}

// FOLLOWING for a new trajectory closes the one still settling; ends without a run, and
// statuses of trajectory 0 (follow mode), are ignored.
TEST(RunRecorder, closes_the_previous_run_when_the_next_one_starts) {
  RunRecorder r("ground_truth");
  EXPECT_FALSE(r.on_status(status(State::kFinished, 5, kStart)).ended);
  EXPECT_FALSE(r.on_status(status(State::kFollowing, 0, kStart)).started);
  EXPECT_FALSE(r.recording());
  r.on_status(status(State::kFollowing, 5, kStart));
  r.on_status(status(State::kFinished, 5, kStart + kSecond));
  const auto next = r.on_status(status(State::kFollowing, 6, kStart + 2 * kSecond));
  ASSERT_TRUE(next.closed);
  EXPECT_EQ(next.closed->trajectory_id, 5u);
  EXPECT_TRUE(next.started);
  EXPECT_EQ(r.trajectory_id(), 6u);
}

// abort(): a running run ends now as not finished; a settling one keeps its own end.
TEST(RunRecorder, aborts_a_running_run_but_keeps_a_finished_one) {
  RunRecorder r("ground_truth");
  r.on_status(status(State::kFollowing, 1, kStart));
  const auto timed_out = r.abort(kStart + 30 * kSecond, "timeout");
  ASSERT_TRUE(timed_out && timed_out->finished);
  EXPECT_FALSE(*timed_out->finished);
  EXPECT_EQ(timed_out->reason, "timeout");
  EXPECT_EQ(timed_out->end_ns, kStart + 30 * kSecond);
  r.on_status(status(State::kFollowing, 2, kStart));
  r.on_status(status(State::kFinished, 2, kStart + kSecond));
  const auto finished = r.abort(kStart + 2 * kSecond, "shutdown");
  ASSERT_TRUE(finished && finished->finished);
  EXPECT_TRUE(*finished->finished);
  EXPECT_EQ(finished->end_ns, kStart + kSecond);
  EXPECT_FALSE(r.abort(kStart, "shutdown"));
}

TEST(RunRecorder, ignores_the_heartbeat_of_a_run_already_written) {
  // After a timeout closed trajectory 1, the follower still repeats FOLLOWING 1 once a second:
  // that must not start a second, partial run of the same trajectory.
  RunRecorder r("ground_truth");
  EXPECT_TRUE(r.on_status(status(State::kFollowing, 1, kStart)).started);
  ASSERT_TRUE(r.abort(kStart + 30 * kSecond, "timeout"));
  EXPECT_FALSE(r.on_status(status(State::kFollowing, 1, kStart + 31 * kSecond)).started);
  EXPECT_FALSE(r.on_pose(kStart + 32 * kSecond, 0.0, 0.0, 0.0, 0));
  // A new trajectory starts a run as usual.
  EXPECT_TRUE(r.on_status(status(State::kFollowing, 2, kStart + 33 * kSecond)).started);
}

// The follower's own pose goes into 'measured', on the run's time base, apart from 'actual'.
TEST(RunRecorder, records_the_measured_pose_beside_the_actual_one) {
  RunRecorder r("ground_truth");
  EXPECT_FALSE(r.on_measured_pose(kStart, 0.0, 0.0, 0.0, 3));  // no run yet
  r.on_status(status(State::kFollowing, 1, kStart));
  EXPECT_TRUE(r.on_pose(kStart + 20'000'000, 0.1, 0.0, 0.0, 4));
  EXPECT_TRUE(r.on_measured_pose(kStart + 20'000'000, 0.1, 0.002, 0.0, 3));  // same stamp: ok
  EXPECT_FALSE(r.on_measured_pose(kStart + 20'000'000, 0.1, 0.002, 0.0, 3));  // repeated
  EXPECT_TRUE(r.on_measured_pose(kStart + 30'000'000, 0.2, 0.002, 0.0, 3));
  const auto run = r.close();
  ASSERT_TRUE(run);
  ASSERT_EQ(run->actual.size(), 1u);
  ASSERT_EQ(run->measured.size(), 2u);
  EXPECT_NEAR(run->measured[1].t_s, 0.03, 1e-12);
  EXPECT_EQ(run->measured[0].y_m, 0.002);
  EXPECT_EQ(run->measured[0].source, 3u);
}
