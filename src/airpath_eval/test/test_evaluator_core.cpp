// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "airpath_eval/evaluator_core.hpp"
#include "airpath_eval/run_csv.hpp"
#include "eval_test_util.hpp"

using airpath::eval::ActualSample;
using airpath::eval::evaluate;
using airpath::eval::Report;
using airpath::eval::report_json;
using airpath::eval::RunData;
using airpath::eval::test::corner_plan;
using airpath::eval::test::corner_run;
using airpath::eval::test::offset_run;
using airpath::eval::test::slurp;
using airpath::eval::test::straight_plan;
using airpath::eval::test::TempDir;

namespace {

RunData straight_run(double offset_m) {
  RunData run;
  run.trajectory_id = 4;
  run.controller = "tracking";
  run.settings = {{"rate_hz", "50"}, {"k_y", "12"}, {"a_setting", "x"}};
  run.actual_source = "ground_truth";
  run.finished = true;
  run.planned = straight_plan();
  run.actual = offset_run(offset_m);
  return run;
}

}  // namespace

// Every actual point is 3 mm beside the line: RMS, maximum and mean are all 3 mm.
TEST(Evaluate, gives_the_offset_of_points_beside_a_straight_plan) {
  const Report r = evaluate(straight_run(0.003));
  EXPECT_NEAR(r.rms_mm, 3.0, 1e-9);
  EXPECT_NEAR(r.max_mm, 3.0, 1e-9);
  EXPECT_NEAR(r.mean_mm, 3.0, 1e-9);
  EXPECT_EQ(r.samples, 81u);
  EXPECT_NEAR(r.path_length_m, 1.0, 1e-12);
  EXPECT_NEAR(r.actual_length_m, 0.8, 1e-12);  // x from 0.1 to 0.9 m at constant y
  // The last point (0.9, 0.003) to the end (1, 0): hypot(100, 3) mm.
  EXPECT_NEAR(r.goal_error_mm, std::hypot(100.0, 3.0), 1e-9);
  EXPECT_EQ(r.controller, "tracking");
  EXPECT_EQ(r.trajectory_id, 4u);
  // The follower said FINISHED, but the last pose is 100 mm from the end (tolerance 10 mm).
  ASSERT_TRUE(r.finished.has_value());
  EXPECT_FALSE(*r.finished);
  EXPECT_EQ(r.reason, "goal not reached");
  EXPECT_EQ(r.actual_source, "ground_truth");
}

// Offsets alternating 1 mm and -3 mm: RMS sqrt((1 + 9) / 2) = sqrt(5), max 3, mean 2 mm.
TEST(Evaluate, separates_rms_max_and_mean_of_uneven_offsets) {
  RunData run = straight_run(0.0);
  for (size_t i = 0; i < run.actual.size(); ++i) {
    run.actual[i].y_m = i % 2 == 0 ? 0.001 : -0.003;
  }
  run.actual.pop_back();  // an even count: as many of each
  const Report r = evaluate(run);
  EXPECT_NEAR(r.rms_mm, std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(r.max_mm, 3.0, 1e-9);
  EXPECT_NEAR(r.mean_mm, 2.0, 1e-9);
}

// Points past the end of the plan count with their distance to its end point.
TEST(Evaluate, measures_points_past_the_end_to_the_end_point) {
  RunData run = straight_run(0.0);
  run.actual = {{0.0, 1.004, 0.003, 0.0, 0}};  // 4 mm past the end, 3 mm beside: 5 mm
  const Report r = evaluate(run);
  EXPECT_NEAR(r.rms_mm, 5.0, 1e-9);
  EXPECT_NEAR(r.goal_error_mm, 5.0, 1e-9);
}

// With the run's stamps the duration is from the first sample to the end status; without
// them, to the last sample; without sample times it is unknown.
TEST(Evaluate, takes_the_duration_from_the_first_sample_to_the_end) {
  RunData run = straight_run(0.001);
  run.start_ns = 1'000'000'000;
  run.end_ns = 6'000'000'000;
  run.actual.erase(run.actual.begin());  // first sample now at t = 0.05 s
  EXPECT_NEAR(*evaluate(run).duration_s, 5.0 - 0.05, 1e-12);
  run.start_ns = run.end_ns = 0;
  EXPECT_NEAR(*evaluate(run).duration_s, 4.0 - 0.05, 1e-12);  // samples 0.05 .. 4.0 s
  for (ActualSample& a : run.actual) {
    a.t_s = std::nan("");
  }
  EXPECT_FALSE(evaluate(run).duration_s.has_value());
}

// Without arc lengths (a CSV without s_m gives NaN here) the planned length is the polyline's.
TEST(Evaluate, uses_the_polyline_length_when_the_plan_has_no_arc_length) {
  RunData run = straight_run(0.001);
  run.planned.back().s_m = std::nan("");
  EXPECT_NEAR(evaluate(run).path_length_m, 1.0, 1e-12);
  run.planned.back().s_m = 1.25;  // the planner's arc length wins when there is one
  EXPECT_NEAR(evaluate(run).path_length_m, 1.25, 1e-12);
}

TEST(Evaluate, refuses_a_run_without_planned_or_actual_samples) {
  RunData run = straight_run(0.001);
  run.actual.clear();
  EXPECT_THROW(evaluate(run), std::invalid_argument);
  run = straight_run(0.001);
  run.planned.clear();
  EXPECT_THROW(evaluate(run), std::invalid_argument);
}

// report.json: the documented key order, settings in the follower's order, null for unknowns.
TEST(ReportJson, lists_the_fields_in_a_stable_order) {
  RunData run = straight_run(0.003);
  run.finished.reset();
  for (ActualSample& a : run.actual) {
    a.t_s = std::nan("");
  }
  const std::string text = report_json(evaluate(run));
  ASSERT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("\n  \"rms_mm\": "), std::string::npos) << text;
  const auto j = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) {
    keys.push_back(key);
  }
  const std::vector<std::string> expected{
    "rms_mm", "max_mm", "mean_mm", "duration_s", "path_length_m", "actual_length_m",
    "goal_error_mm", "samples", "controller", "settings", "trajectory_id", "finished", "reason",
    "actual_source", "tracking_rms_mm", "heading_rms_deg", "moving_rms_mm", "completion",
    "time_ratio", "goal_tolerance_mm", "corners", "segment_rms_mm", "corner_rms_mm",
    "corner_max_mm", "fidelity_rms_mm", "fidelity_max_mm"};
  EXPECT_EQ(keys, expected);
  EXPECT_NEAR(j["rms_mm"].get<double>(), 3.0, 1e-9);
  EXPECT_TRUE(j["duration_s"].is_null());
  EXPECT_TRUE(j["finished"].is_null());
  // Without sample times the time-synchronous figures are unknown; the others are not.
  EXPECT_TRUE(j["tracking_rms_mm"].is_null());
  EXPECT_TRUE(j["moving_rms_mm"].is_null());
  EXPECT_TRUE(j["time_ratio"].is_null());
  EXPECT_NEAR(j["heading_rms_deg"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["completion"].get<double>(), 0.9, 1e-9);  // x reaches 0.9 of the 1 m line
  EXPECT_NEAR(j["goal_tolerance_mm"].get<double>(), 10.0, 1e-12);
  EXPECT_FALSE(j.contains("measured"));  // one source recorded
  // No corners: every sample is on the one segment; the plan carried no fidelity.
  EXPECT_EQ(j["corners"].get<int>(), 0);
  EXPECT_EQ(j["segment_rms_mm"].get<double>(), j["rms_mm"].get<double>());
  for (const char* key : {"corner_rms_mm", "corner_max_mm", "fidelity_rms_mm", "fidelity_max_mm"}) {
    EXPECT_TRUE(j[key].is_null()) << key << ": " << j[key];
  }
  EXPECT_EQ(j["samples"].get<int>(), 81);
  EXPECT_EQ(j["trajectory_id"].get<int>(), 4);
  std::vector<std::string> setting_keys;
  for (const auto& [key, value] : j["settings"].items()) {
    setting_keys.push_back(key + "=" + value.get<std::string>());
  }
  EXPECT_EQ(setting_keys, (std::vector<std::string>{"rate_hz=50", "k_y=12", "a_setting=x"}));
}

// Doubles are written so that they read back to the same value.
TEST(ReportJson, writes_doubles_that_read_back_exactly) {
  Report r;
  r.rms_mm = 0.1 + 0.2;
  r.max_mm = 1.0 / 3.0;
  const auto j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["rms_mm"].get<double>(), 0.1 + 0.2);
  EXPECT_EQ(j["max_mm"].get<double>(), 1.0 / 3.0);
}

// The folder gets all four files, and the CSV files read back to the same samples.
TEST(RunFolder, writes_four_files_that_read_back) {
  const TempDir tmp("folder");
  RunData run = straight_run(0.003);
  run.planned[3].kappa_1_m = 1.0 / 7.0;
  run.actual[5].yaw_rad = 0.1;
  const auto dir = tmp.path() / "runs" / "a" / "b";
  airpath::eval::write_run_folder(dir, run, evaluate(run));
  for (const char* f : {"planned.csv", "actual.csv", "report.json", "plot.png"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / f)) << f;
  }
  std::ifstream planned_in(dir / "planned.csv");
  const auto planned = airpath::eval::read_planned_csv(planned_in, "planned.csv");
  ASSERT_EQ(planned.size(), run.planned.size());
  EXPECT_EQ(planned[3].kappa_1_m, 1.0 / 7.0);
  EXPECT_EQ(planned.back().t_s, run.planned.back().t_s);
  std::ifstream actual_in(dir / "actual.csv");
  const auto actual = airpath::eval::read_actual_csv(actual_in, "actual.csv");
  ASSERT_EQ(actual.size(), run.actual.size());
  EXPECT_EQ(actual[5].yaw_rad, 0.1);
  EXPECT_EQ(actual[7].x_m, run.actual[7].x_m);
  EXPECT_EQ(slurp(dir / "actual.csv").substr(0, 21), "t_s,x_m,y_m,yaw_rad\n0");
  EXPECT_EQ(slurp(dir / "report.json"), report_json(evaluate(run)));
}

// A folder that cannot be created is an exception that names it.
TEST(RunFolder, names_the_path_it_cannot_create) {
  const TempDir tmp("folder_error");
  const std::string blocker = tmp.file("not_a_dir", "x");
  const RunData run = straight_run(0.003);
  try {
    airpath::eval::write_run_folder(std::filesystem::path(blocker) / "run", run, evaluate(run));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(blocker + "/run"), std::string::npos) << e.what();
  }
}

// record_dir, then record_dir/run-2, ...; without it, runs/<stamp>-traj<id>, never reused.
TEST(RunFolder, numbers_later_runs_and_never_reuses_a_stamped_folder) {
  using airpath::eval::run_folder;
  EXPECT_EQ(run_folder("/data/r", 1, 7, "20261217-120000"), std::filesystem::path("/data/r"));
  EXPECT_EQ(run_folder("/data/r", 2, 8, "20261217-120000"),
            std::filesystem::path("/data/r/run-2"));
  EXPECT_EQ(run_folder("/data/r", 3, 9, "x"), std::filesystem::path("/data/r/run-3"));
  const TempDir tmp("cwd");
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(tmp.path());
  const auto first = run_folder("", 1, 7, "20261217-120000");
  EXPECT_EQ(first, std::filesystem::path("runs/20261217-120000-traj7"));
  std::filesystem::create_directories(first);
  EXPECT_EQ(run_folder("", 2, 7, "20261217-120000"),
            std::filesystem::path("runs/20261217-120000-traj7-2"));
  std::filesystem::current_path(cwd);
}

// The run-score figures: runs along the 1 m plan of straight_plan() (0.2 m/s, so 5 s), sampled
// every 0.05 s with t_s from the first FOLLOWING (start_ns set), unless a test says otherwise.
namespace {

using airpath::eval::EvalSettings;
using airpath::eval::PlannedSample;
using airpath::eval::Vec2;

constexpr double kStep = 0.05;

// Samples at t = from_s, from_s + kStep, ..., to_s at 'position'(t) with heading 'yaw'(t).
template <class Position, class Yaw>
std::vector<ActualSample> sampled(double from_s, double to_s, Position position, Yaw yaw) {
  std::vector<ActualSample> out;
  const int n = static_cast<int>(std::lround((to_s - from_s) / kStep));
  for (int i = 0; i <= n; ++i) {
    const double t = from_s + kStep * i;
    const Vec2 p = position(t);
    out.push_back({t, p.x, p.y, yaw(t), 0});
  }
  return out;
}

template <class Position>
std::vector<ActualSample> sampled(double from_s, double to_s, Position position) {
  return sampled(from_s, to_s, position, [](double) { return 0.0; });
}

RunData timed_run(std::vector<ActualSample> actual) {
  RunData run;
  run.trajectory_id = 7;
  run.controller = "tracking";
  run.actual_source = "ground_truth";
  run.start_ns = 1'000'000'000;
  run.end_ns = 7'000'000'000;
  run.finished = true;
  run.planned = straight_plan();
  run.actual = std::move(actual);
  return run;
}

// A full circle of radius 0.5 m from the origin heading +x, left turn, back to the origin:
// samples 5 mm apart with the planner's heading and times at 0.2 m/s.
std::vector<PlannedSample> loop_plan() {
  constexpr double kR = 0.5;
  const int n = static_cast<int>(std::lround(2.0 * M_PI * kR / 0.005));
  std::vector<PlannedSample> out;
  for (int i = 0; i <= n; ++i) {
    const double s = 2.0 * M_PI * kR * i / n;
    const double th = s / kR;
    out.push_back({s, s / 0.2, kR * std::sin(th), kR * (1.0 - std::cos(th)), th, 1.0 / kR, 0.2});
  }
  return out;
}

// A figure eight (lemniscate of Gerono x = A sin u, y = A sin u cos u, A = 0.5 m, 600 steps of
// u) that crosses itself at the origin: at u = 0 and 2 pi heading 45 deg, at u = pi 135 deg.
// The three crossing samples are exactly (0, 0) (sin pi is 1.2e-16 in doubles), so both
// branches pass through the same point.
std::vector<PlannedSample> figure_eight_plan() {
  constexpr double kA = 0.5;
  constexpr int kSteps = 600;
  std::vector<PlannedSample> out;
  for (int i = 0; i <= kSteps; ++i) {
    const double u = 2.0 * M_PI * i / kSteps;
    const bool crossing = i % (kSteps / 2) == 0;
    const double x = crossing ? 0.0 : kA * std::sin(u);
    const double y = crossing ? 0.0 : kA * std::sin(u) * std::cos(u);
    const double s = out.empty() ? 0.0 : out.back().s_m + std::hypot(x - out.back().x_m,
                                                                     y - out.back().y_m);
    out.push_back({s, s / 0.2, x, y, std::atan2(std::cos(2.0 * u), std::cos(u)), 0.0, 0.2});
  }
  return out;
}

}  // namespace

// On time, 3 mm beside the plan: every distance, in space and in time, is 3 mm; the whole path
// is done in the planned 5 s, at the goal (3 mm < 10 mm): finished.
TEST(RunScore, an_offset_run_on_time_scores_its_offset_everywhere) {
  const Report r = evaluate(
    timed_run(sampled(0.0, 5.0, [](double t) { return Vec2{0.2 * t, 0.003}; })));
  EXPECT_NEAR(r.rms_mm, 3.0, 1e-9);
  ASSERT_TRUE(r.tracking_rms_mm && r.moving_rms_mm && r.heading_rms_deg && r.time_ratio);
  EXPECT_NEAR(*r.tracking_rms_mm, 3.0, 1e-9);
  EXPECT_NEAR(*r.moving_rms_mm, 3.0, 1e-9);
  EXPECT_NEAR(*r.heading_rms_deg, 0.0, 1e-12);
  EXPECT_NEAR(r.completion, 1.0, 1e-12);
  EXPECT_NEAR(*r.time_ratio, 1.0, 1e-9);  // moving from t = 0 to 5 s, planned 5 s
  ASSERT_TRUE(r.finished);
  EXPECT_TRUE(*r.finished);
  EXPECT_EQ(r.reason, "");
  EXPECT_NEAR(r.goal_tolerance_mm, 10.0, 1e-12);
}

// On the curve but 0.5 s late (0.2 m/s x 0.5 s = 100 mm behind where the plan is at every
// sample between 0.5 and 5 s): rms ~0 but tracking 100 mm. Offline (no FOLLOWING stamp) the
// trajectory starts at the first motion, t = 0.5 s, and the same run is on time.
TEST(RunScore, a_lagging_robot_on_the_curve_has_rms_0_but_a_large_tracking_error) {
  RunData run = timed_run(sampled(0.5, 5.0, [](double t) { return Vec2{0.2 * (t - 0.5), 0.0}; }));
  const Report late = evaluate(run);
  EXPECT_NEAR(late.rms_mm, 0.0, 1e-9);
  ASSERT_TRUE(late.tracking_rms_mm);
  EXPECT_NEAR(*late.tracking_rms_mm, 100.0, 1e-6);
  run.start_ns = run.end_ns = 0;
  const Report offline = evaluate(run);
  ASSERT_TRUE(offline.tracking_rms_mm);
  EXPECT_NEAR(*offline.tracking_rms_mm, 0.0, 1e-6);
}

// Stopped at half the path (0.5 m in 2.5 s, then at rest until 5 s) although the follower
// said FINISHED: completion 0.5, 500 mm from the goal, not finished; moving 2.5 s of 5 s.
TEST(RunScore, a_run_stopped_at_half_the_path_is_half_complete_and_unfinished) {
  const Report r = evaluate(timed_run(
    sampled(0.0, 5.0, [](double t) { return Vec2{0.2 * std::min(t, 2.5), 0.0}; })));
  EXPECT_NEAR(r.completion, 0.5, 1e-9);
  EXPECT_NEAR(r.goal_error_mm, 500.0, 1e-9);
  ASSERT_TRUE(r.finished);
  EXPECT_FALSE(*r.finished);
  EXPECT_EQ(r.reason, "goal not reached");
  ASSERT_TRUE(r.time_ratio);
  EXPECT_NEAR(*r.time_ratio, 2.5 / 5.0, 1e-9);
  EXPECT_NEAR(r.rms_mm, 0.0, 1e-9);  // the old score: perfect
  // A tolerance wider than 500 mm takes that as the goal: finished.
  EXPECT_TRUE(*evaluate(timed_run(sampled(0.0, 5.0, [](double t) {
                          return Vec2{0.2 * std::min(t, 2.5), 0.0};
                        })), EvalSettings{0.6}).finished);
}

// At rest 5 mm beside the plan for the first 50 samples (0 .. 2.45 s), then driving 1 mm
// beside it (51 samples, 2.5 .. 5 s): moving_rms 1 mm, rms sqrt((50 x 25 + 51 x 1) / 101);
// moving from 2.45 s (the start of the first moving step) to 5 s.
TEST(RunScore, moving_rms_leaves_out_the_samples_at_rest) {
  std::vector<ActualSample> actual =
    sampled(0.0, 2.45, [](double) { return Vec2{0.2, 0.005}; });
  const std::vector<ActualSample> driving =
    sampled(2.5, 5.0, [](double t) { return Vec2{0.2 + 0.8 * (t - 2.5) / 2.5, 0.001}; });
  actual.insert(actual.end(), driving.begin(), driving.end());
  ASSERT_EQ(actual.size(), 101u);
  const Report r = evaluate(timed_run(actual));
  ASSERT_TRUE(r.moving_rms_mm && r.time_ratio);
  EXPECT_NEAR(*r.moving_rms_mm, 1.0, 1e-9);
  EXPECT_NEAR(r.rms_mm, std::sqrt((50.0 * 25.0 + 51.0) / 101.0), 1e-9);
  EXPECT_NEAR(*r.time_ratio, (5.0 - 2.45) / 5.0, 1e-9);
}

// Turning on the spot (10 mrad every 0.05 s = 0.2 rad/s) is motion; a robot that never moves
// or turns has no moving_rms and no time ratio.
TEST(RunScore, turning_on_the_spot_is_motion_and_standing_still_is_not) {
  const Report turning = evaluate(timed_run(
    sampled(0.0, 1.0, [](double) { return Vec2{0.0, 0.002}; }, [](double t) { return 0.2 * t; })));
  ASSERT_TRUE(turning.moving_rms_mm && turning.time_ratio);
  EXPECT_NEAR(*turning.moving_rms_mm, 2.0, 1e-9);
  EXPECT_NEAR(*turning.time_ratio, 1.0 / 5.0, 1e-9);
  const Report still =
    evaluate(timed_run(sampled(0.0, 1.0, [](double) { return Vec2{0.0, 0.002}; })));
  EXPECT_FALSE(still.moving_rms_mm);
  EXPECT_FALSE(still.time_ratio);
  EXPECT_NEAR(still.completion, 0.0, 1e-12);
}

// Heading 0.1 rad off the line (once written as 2 pi + 0.1): 0.1 rad = 5.7296 degrees, with
// the planner's yaw_rad and, without it, the direction of the planned polyline.
TEST(RunScore, heading_error_is_against_the_planned_tangent) {
  RunData run = timed_run(sampled(0.0, 5.0, [](double t) { return Vec2{0.2 * t, 0.0}; },
                                  [](double t) { return t < 2.5 ? 0.1 : 2.0 * M_PI + 0.1; }));
  ASSERT_TRUE(evaluate(run).heading_rms_deg);
  EXPECT_NEAR(*evaluate(run).heading_rms_deg, 0.1 * 180.0 / M_PI, 1e-9);
  for (PlannedSample& p : run.planned) {
    p.yaw_rad = std::nan("");
  }
  EXPECT_NEAR(*evaluate(run).heading_rms_deg, 0.1 * 180.0 / M_PI, 1e-9);
  for (ActualSample& a : run.actual) {
    a.yaw_rad = std::nan("");
  }
  EXPECT_FALSE(evaluate(run).heading_rms_deg);
}

// On the loop, 0.05 rad off its tangent all the way round: the planner's heading between
// samples gives 0.05 rad (the chord's direction alone would be up to 5 mrad off).
TEST(RunScore, heading_error_follows_a_curved_plan) {
  RunData run = timed_run({});
  run.planned = loop_plan();
  run.actual = sampled(0.0, 15.7, [](double t) {
    const double th = 0.4 * t + 0.0013;  // between the planned samples
    return Vec2{0.5 * std::sin(th), 0.5 * (1.0 - std::cos(th))};
  }, [](double t) { return 0.4 * t + 0.0013 + 0.05; });
  const Report r = evaluate(run);
  ASSERT_TRUE(r.heading_rms_deg);
  EXPECT_NEAR(*r.heading_rms_deg, 0.05 * 180.0 / M_PI, 0.01);
}

// Where the path crosses itself the heading is compared with the tangent at the sample's own
// place on the path, not the other branch's (90 deg off here): driving the figure eight
// exactly, or 1 mm to its left (where the crossing samples lie on the other branch), with the
// planned heading scores ~0 (the nearest point of the whole plan gave 3.7 and 6.4 deg).
TEST(RunScore, heading_error_at_a_self_crossing_is_against_the_own_branch) {
  RunData run = timed_run({});
  run.planned = figure_eight_plan();
  for (const PlannedSample& p : run.planned) {
    run.actual.push_back({p.t_s, p.x_m, p.y_m, p.yaw_rad, 0});
  }
  const Report exact = evaluate(run);
  ASSERT_TRUE(exact.heading_rms_deg);
  EXPECT_NEAR(*exact.heading_rms_deg, 0.0, 1e-9);
  EXPECT_NEAR(exact.rms_mm, 0.0, 1e-9);
  EXPECT_NEAR(exact.completion, 1.0, 1e-12);
  for (ActualSample& a : run.actual) {
    a.x_m -= 0.001 * std::sin(a.yaw_rad);
    a.y_m += 0.001 * std::cos(a.yaw_rad);
  }
  const Report beside = evaluate(run);
  ASSERT_TRUE(beside.heading_rms_deg);
  EXPECT_NEAR(*beside.heading_rms_deg, 0.0, 0.01);
  EXPECT_NEAR(beside.completion, 1.0, 1e-3);
}

// Completion follows the path: waiting 10 mm behind the start of a closed loop (right beside
// its end) is 0, not 1; driving the loop once round is 1.
TEST(RunScore, completion_is_monotone_progress_not_the_nearest_point) {
  RunData run = timed_run({});
  run.planned = loop_plan();
  run.actual = sampled(0.0, 2.0, [](double) { return Vec2{-0.01, 0.0001}; });
  EXPECT_NEAR(evaluate(run).completion, 0.0, 1e-9);
  run.actual = sampled(0.0, 15.75, [](double t) {  // 0.4 rad/s x 15.75 s > 2 pi
    const double th = std::min(0.4 * t, 2.0 * M_PI);
    return Vec2{0.5 * std::sin(th), 0.5 * (1.0 - std::cos(th))};
  });
  EXPECT_NEAR(evaluate(run).completion, 1.0, 1e-9);
}

// Only FINISHED without a reason, at the goal, is finished; an unknown status stays unknown.
TEST(RunScore, finished_needs_the_followers_finish_and_the_goal) {
  RunData run = timed_run(sampled(0.0, 5.0, [](double t) { return Vec2{0.2 * t, 0.0}; }));
  EXPECT_TRUE(*evaluate(run).finished);
  run.reason = "goal not reached";  // the follower's own goal timeout
  EXPECT_FALSE(*evaluate(run).finished);
  run.reason = "bumper";
  run.finished = false;
  EXPECT_FALSE(*evaluate(run).finished);
  EXPECT_EQ(evaluate(run).reason, "bumper");
  run.finished.reset();
  run.reason.clear();
  EXPECT_FALSE(evaluate(run).finished.has_value());
  // 0.011 m from the end: outside the default 0.01 m, inside 0.02 m.
  run.finished = true;
  run.actual.back().y_m = 0.011;
  EXPECT_FALSE(*evaluate(run).finished);
  EXPECT_TRUE(*evaluate(run, EvalSettings{0.02}).finished);
}

// The follower's own pose is scored beside the ground truth, under 'measured'.
TEST(RunScore, scores_the_measured_pose_beside_the_ground_truth) {
  RunData run = timed_run(sampled(0.0, 5.0, [](double t) { return Vec2{0.2 * t, 0.001}; }));
  run.measured = sampled(0.0, 4.0, [](double t) { return Vec2{0.2 * t, -0.002}; });
  const Report r = evaluate(run);
  EXPECT_NEAR(r.rms_mm, 1.0, 1e-9);
  ASSERT_TRUE(r.measured);
  EXPECT_NEAR(r.measured->rms_mm, 2.0, 1e-9);
  EXPECT_EQ(r.measured->samples, 81u);
  EXPECT_NEAR(r.measured->completion, 0.8, 1e-9);
  ASSERT_TRUE(r.measured->tracking_rms_mm);
  EXPECT_NEAR(*r.measured->tracking_rms_mm, 2.0, 1e-9);
  const auto j = nlohmann::ordered_json::parse(report_json(r));
  EXPECT_NEAR(j["rms_mm"].get<double>(), 1.0, 1e-9);  // the ground truth stays on top
  std::vector<std::string> keys;
  for (const auto& [key, value] : j["measured"].items()) {
    keys.push_back(key);
  }
  EXPECT_EQ(keys, (std::vector<std::string>{"rms_mm", "max_mm", "mean_mm", "actual_length_m",
                                            "goal_error_mm", "samples", "tracking_rms_mm",
                                            "heading_rms_deg", "moving_rms_mm", "completion",
                                            "time_ratio"}));
  EXPECT_NEAR(j["measured"]["rms_mm"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["measured"]["time_ratio"].get<double>(), 4.0 / 5.0, 1e-9);
  // measured.csv goes into the folder, in actual.csv's format.
  const TempDir tmp("measured");
  airpath::eval::write_run_folder(tmp.path(), run, r);
  std::ifstream in(tmp.path() / "measured.csv");
  const auto back = airpath::eval::read_actual_csv(in, "measured.csv");
  ASSERT_EQ(back.size(), run.measured.size());
  EXPECT_EQ(back[3].y_m, -0.002);
  EXPECT_EQ(slurp(tmp.path() / "measured.csv").substr(0, 20), "t_s,x_m,y_m,yaw_rad\n");
}

// The log line of a run that did not finish says so first.
TEST(RunScore, the_summary_of_an_unfinished_run_starts_with_unfinished) {
  const Report half = evaluate(timed_run(
    sampled(0.0, 5.0, [](double t) { return Vec2{0.2 * std::min(t, 2.5), 0.0}; })));
  const std::string line = airpath::eval::report_summary(half);
  EXPECT_EQ(line.rfind("UNFINISHED: trajectory 7 (tracking) goal not reached: completion 0.500, "
                       "goal error 500.0 mm, rms 0.000 mm", 0), 0u) << line;
  const Report done =
    evaluate(timed_run(sampled(0.0, 5.0, [](double t) { return Vec2{0.2 * t, 0.0}; })));
  const std::string ok = airpath::eval::report_summary(done);
  EXPECT_EQ(ok.rfind("trajectory 7 (tracking) finished: rms 0.000 mm", 0), 0u) << ok;
  EXPECT_EQ(ok.find("UNFINISHED"), std::string::npos) << ok;
}

// Without sample times (an offline CSV of x_m, y_m only) the log line leaves out the figures
// that need them instead of printing "n/a" or 0 s.
TEST(RunScore, the_summary_leaves_out_the_figures_without_times) {
  RunData run;
  run.planned = straight_plan();
  run.actual = offset_run(0.003);
  for (ActualSample& a : run.actual) {
    a.t_s = std::nan("");
    a.yaw_rad = std::nan("");
  }
  const Report r = evaluate(run);
  EXPECT_FALSE(r.tracking_rms_mm || r.duration_s || r.heading_rms_deg);
  EXPECT_EQ(airpath::eval::report_summary(r),
            "trajectory 0 () finished: rms 3.000 mm, max 3.000 mm, 81 samples, completion 0.900");
}

// A run on the plan except 2 mm off within kCornerRadiusM of its one corner: the segments
// score 0, the corner 2 mm, and the overall RMS is the corner's share of it.
TEST(CornerScore, separates_the_error_at_a_corner_from_the_segments) {
  RunData run;
  run.planned = corner_plan();
  run.actual = corner_run();
  run.fidelity = airpath::eval::plan_fidelity(1.25, 3.5);
  const Report r = evaluate(run);
  EXPECT_EQ(r.corners, 1u);
  ASSERT_EQ(r.samples, 99u);
  EXPECT_NEAR(r.rms_mm, std::sqrt(5.0 * 4.0 / 99.0), 1e-9);
  EXPECT_NEAR(r.max_mm, 2.0, 1e-9);
  ASSERT_TRUE(r.segment_rms_mm && r.corner_rms_mm && r.corner_max_mm);
  EXPECT_NEAR(*r.segment_rms_mm, 0.0, 1e-9);
  EXPECT_NEAR(*r.corner_rms_mm, 2.0, 1e-9);
  EXPECT_NEAR(*r.corner_max_mm, 2.0, 1e-9);
  EXPECT_NEAR(r.completion, 1.0, 1e-9);  // through the corner's duplicated sample to the end
  const auto j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["corners"].get<int>(), 1);
  EXPECT_NEAR(j["segment_rms_mm"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["corner_rms_mm"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["corner_max_mm"].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(j["fidelity_rms_mm"].get<double>(), 1.25);
  EXPECT_EQ(j["fidelity_max_mm"].get<double>(), 3.5);
  const std::string line = airpath::eval::report_summary(r);
  EXPECT_NE(line.find("max 2.000 mm (1 corner, segments rms 0.000 mm, at corners rms 2.000 mm, "
                      "max 2.000 mm)"), std::string::npos) << line;

  // The same plan without its corner flag: one segment, no corner figures.
  for (airpath::eval::PlannedSample& p : run.planned) {
    p.corner = false;
  }
  const Report smooth = evaluate(run);
  EXPECT_EQ(smooth.corners, 0u);
  ASSERT_TRUE(smooth.segment_rms_mm);
  EXPECT_EQ(*smooth.segment_rms_mm, smooth.rms_mm);
  EXPECT_FALSE(smooth.corner_rms_mm || smooth.corner_max_mm);
  EXPECT_EQ(airpath::eval::report_summary(smooth).find("corner"), std::string::npos);
}

// Samples only near the corner: no segment figure, the corner's; the measured pose gets its own.
TEST(CornerScore, a_run_only_at_the_corner_has_no_segment_rms) {
  RunData run;
  run.planned = corner_plan();
  run.actual = corner_run();
  run.actual.erase(run.actual.begin() + 52, run.actual.end());  // up to (0.502, 0.02)
  run.actual.erase(run.actual.begin(), run.actual.begin() + 47);  // from (0.48, -0.002)
  run.measured = corner_run();
  const Report r = evaluate(run);
  ASSERT_EQ(r.samples, 5u);
  EXPECT_FALSE(r.segment_rms_mm);
  ASSERT_TRUE(r.corner_rms_mm && r.corner_max_mm);
  EXPECT_NEAR(*r.corner_rms_mm, 2.0, 1e-9);
  ASSERT_TRUE(r.measured && r.measured->segment_rms_mm && r.measured->corner_rms_mm);
  EXPECT_NEAR(*r.measured->segment_rms_mm, 0.0, 1e-9);
  EXPECT_NEAR(*r.measured->corner_rms_mm, 2.0, 1e-9);
  const auto j = nlohmann::json::parse(report_json(r));
  EXPECT_TRUE(j["segment_rms_mm"].is_null());
  EXPECT_FALSE(j["measured"].contains("segment_rms_mm"));  // the top level's figures only
}

// The plan's fidelity is known only when the planner measured it: zeros (a planner that does
// not) and non-finite or negative values are none.
TEST(PlanFidelity, is_none_unless_the_planner_measured_it) {
  using airpath::eval::plan_fidelity;
  const auto known = plan_fidelity(0.8, 2.5);
  ASSERT_TRUE(known.rms_mm && known.max_mm);
  EXPECT_EQ(*known.rms_mm, 0.8);
  EXPECT_EQ(*known.max_mm, 2.5);
  EXPECT_TRUE(plan_fidelity(0.0, 0.4).max_mm);  // the rms rounds to 0 on a near-exact fit
  for (const auto& [rms, max] : std::vector<std::pair<double, double>>{
         {0.0, 0.0}, {std::nan(""), 1.0}, {1.0, std::nan("")}, {-1.0, 2.0}, {1.0, INFINITY}}) {
    const auto f = plan_fidelity(rms, max);
    EXPECT_FALSE(f.rms_mm || f.max_mm) << rms << ", " << max;
  }
}

// planned.csv of a plan with corners has a last column 'corner' (1 at each corner) that reads
// back; the report from the read-back files is the same.
TEST(RunFolder, keeps_the_corners_in_planned_csv) {
  const TempDir tmp("corner_folder");
  RunData run;
  run.planned = corner_plan();
  run.actual = corner_run();
  airpath::eval::write_run_folder(tmp.path(), run, evaluate(run));
  const std::string text = slurp(tmp.path() / "planned.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), "s_m,t_s,x_m,y_m,yaw_rad,kappa_1_m,v_m_s,corner");
  std::ifstream in(tmp.path() / "planned.csv");
  RunData back;
  back.planned = airpath::eval::read_planned_csv(in, "planned.csv");
  ASSERT_EQ(back.planned.size(), run.planned.size());
  for (size_t i = 0; i < run.planned.size(); ++i) {
    EXPECT_EQ(back.planned[i].corner, i == 100) << i;
  }
  back.actual = run.actual;
  EXPECT_EQ(report_json(evaluate(back)), report_json(evaluate(run)));
}
