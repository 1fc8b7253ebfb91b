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
  ASSERT_TRUE(r.finished.has_value());
  EXPECT_TRUE(*r.finished);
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
    "actual_source"};
  EXPECT_EQ(keys, expected);
  EXPECT_NEAR(j["rms_mm"].get<double>(), 3.0, 1e-9);
  EXPECT_TRUE(j["duration_s"].is_null());
  EXPECT_TRUE(j["finished"].is_null());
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
