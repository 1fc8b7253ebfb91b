// Copyright 2026 airpath developers. Apache-2.0.
// Runs the built `airpath-eval` executable (AIRPATH_EVAL_CLI, set by CMake).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "airpath_eval/plot_core.hpp"
#include "eval_test_util.hpp"

namespace fs = std::filesystem;
using airpath::eval::test::slurp;
using airpath::eval::test::TempDir;

namespace {

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(fs::exists(AIRPATH_EVAL_CLI)) << AIRPATH_EVAL_CLI; }

  // Runs airpath-eval with 'args'; returns the exit code, keeps stdout and stderr.
  int run(const std::string& args) {
    const fs::path out = tmp_.path() / "stdout.txt";
    const fs::path err = tmp_.path() / "stderr.txt";
    const std::string cmd = std::string("'") + AIRPATH_EVAL_CLI + "' " + args + " > '" +
                            out.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    out_ = slurp(out);
    err_ = slurp(err);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // Planned: the x axis from 0 to 1 m every 0.1 m; actual: 9 points 3 mm above it.
  void write_line_files() {
    std::string planned = "s_m,t_s,x_m,y_m,yaw_rad,kappa_1_m,v_m_s\n";
    for (int i = 0; i <= 10; ++i) {
      planned += std::to_string(0.1 * i) + "," + std::to_string(0.5 * i) + "," +
                 std::to_string(0.1 * i) + ",0,0,0,0.2\n";
    }
    std::string actual = "t_s,x_m,y_m,yaw_rad\n";
    for (int i = 1; i <= 9; ++i) {
      actual += std::to_string(0.5 * i) + "," + std::to_string(0.1 * i) + ",0.003,0\n";
    }
    planned_ = tmp_.file("P.csv", planned);
    actual_ = tmp_.file("A.csv", actual);
  }

  TempDir tmp_{"cli"};
  std::string planned_;
  std::string actual_;
  std::string out_;
  std::string err_;
};

}  // namespace

// Points 3 mm beside a straight line: RMS and maximum 3.000 mm, printed as report.json.
TEST_F(EvalCli, reports_a_known_offset_as_json) {
  write_line_files();
  ASSERT_EQ(run("--planned " + planned_ + " --actual " + actual_ + " --controller seed_arc"), 0)
    << err_;
  EXPECT_EQ(err_, "");
  const auto j = nlohmann::json::parse(out_);
  EXPECT_NEAR(j["rms_mm"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(j["max_mm"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(j["mean_mm"].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(j["samples"].get<int>(), 9);
  EXPECT_NEAR(j["path_length_m"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["actual_length_m"].get<double>(), 0.8, 1e-9);
  EXPECT_NEAR(j["duration_s"].get<double>(), 4.0, 1e-9);  // t = 0.5 .. 4.5 s
  EXPECT_NEAR(j["goal_error_mm"].get<double>(), std::hypot(100.0, 3.0), 1e-6);
  EXPECT_EQ(j["controller"], "seed_arc");
  EXPECT_TRUE(j["finished"].is_null());  // offline: unknown
  // Offline the trajectory starts at the first motion (t = 0.5 s, x = 0.1 m): the plan is then
  // 100 mm behind the robot at every sample, and 3 mm beside it.
  EXPECT_NEAR(j["tracking_rms_mm"].get<double>(), std::hypot(100.0, 3.0), 1e-6);
  EXPECT_NEAR(j["heading_rms_deg"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["moving_rms_mm"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(j["completion"].get<double>(), 0.9, 1e-9);
  EXPECT_NEAR(j["time_ratio"].get<double>(), 4.0 / 5.0, 1e-9);  // moving 0.5 .. 4.5 s of 5 s
  EXPECT_NEAR(j["goal_tolerance_mm"].get<double>(), 10.0, 1e-12);
  EXPECT_FALSE(j.contains("measured"));
}

// t_s and yaw_rad are optional: a pair of x_m,y_m-only files (the points of
// write_line_files()) is scored (exit 0) with the same RMS, maximum and completion, and the
// figures that need times or headings are null. An actual file with times but no headings has
// the time figures but no heading; a plan without times has no tracking and no time ratio.
TEST_F(EvalCli, accepts_files_without_the_time_or_heading_columns) {
  std::string planned = "# no times\nx_m,y_m\n";
  for (int i = 0; i <= 10; ++i) {
    planned += std::to_string(0.1 * i) + ",0\n";
  }
  std::string actual = "y_m,x_m\n";
  for (int i = 1; i <= 9; ++i) {
    actual += "0.003," + std::to_string(0.1 * i) + "\n";
  }
  const std::string plan_xy = tmp_.file("plan_xy.csv", planned);
  const std::string actual_xy = tmp_.file("actual_xy.csv", actual);
  ASSERT_EQ(run("--planned " + plan_xy + " --actual " + actual_xy), 0) << err_;
  EXPECT_EQ(err_, "");
  auto j = nlohmann::json::parse(out_);
  EXPECT_NEAR(j["rms_mm"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(j["max_mm"].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(j["samples"].get<int>(), 9);
  EXPECT_NEAR(j["path_length_m"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["completion"].get<double>(), 0.9, 1e-9);
  for (const char* key :
       {"duration_s", "tracking_rms_mm", "heading_rms_deg", "moving_rms_mm", "time_ratio"}) {
    EXPECT_TRUE(j[key].is_null()) << key << ": " << j[key];
  }

  write_line_files();  // timed, with headings
  const std::string headless =
    tmp_.file("headless.csv", "t_s,x_m,y_m\n0.5,0.1,0.003\n1,0.2,0.003\n");
  ASSERT_EQ(run("--planned " + planned_ + " --actual " + headless), 0) << err_;
  j = nlohmann::json::parse(out_);
  EXPECT_TRUE(j["heading_rms_deg"].is_null());
  EXPECT_NEAR(j["tracking_rms_mm"].get<double>(), std::hypot(100.0, 3.0), 1e-6);
  EXPECT_NEAR(j["time_ratio"].get<double>(), 0.5 / 5.0, 1e-9);
  ASSERT_EQ(run("--planned " + plan_xy + " --actual " + actual_), 0) << err_;
  j = nlohmann::json::parse(out_);
  EXPECT_TRUE(j["tracking_rms_mm"].is_null());
  EXPECT_TRUE(j["time_ratio"].is_null());
  EXPECT_NEAR(j["moving_rms_mm"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(j["heading_rms_deg"].get<double>(), 0.0, 1e-12);
}

// A run folder's files with a corner give the same corner and segment figures offline; the
// plan's fidelity is not in the files (null).
TEST_F(EvalCli, reports_the_corners_of_a_run_folder_from_its_files) {
  airpath::eval::RunData data;
  data.planned = airpath::eval::test::corner_plan();
  data.actual = airpath::eval::test::corner_run();
  data.fidelity = airpath::eval::plan_fidelity(1.25, 3.5);
  const fs::path dir = tmp_.path() / "run";
  airpath::eval::write_run_folder(dir, data, airpath::eval::evaluate(data));
  const auto folder = nlohmann::json::parse(slurp(dir / "report.json"));
  ASSERT_EQ(run("--planned " + (dir / "planned.csv").string() + " --actual " +
                (dir / "actual.csv").string()), 0) << err_;
  const auto j = nlohmann::json::parse(out_);
  EXPECT_EQ(j["corners"].get<int>(), 1);
  EXPECT_NEAR(j["segment_rms_mm"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["corner_rms_mm"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["corner_max_mm"].get<double>(), 2.0, 1e-9);
  for (const char* key : {"rms_mm", "corners", "segment_rms_mm", "corner_rms_mm",
                          "corner_max_mm"}) {
    EXPECT_EQ(j[key], folder[key]) << key;
  }
  EXPECT_EQ(folder["fidelity_rms_mm"].get<double>(), 1.25);
  EXPECT_EQ(folder["fidelity_max_mm"].get<double>(), 3.5);
  EXPECT_TRUE(j["fidelity_rms_mm"].is_null());
  EXPECT_TRUE(j["fidelity_max_mm"].is_null());
}

// --report writes the same JSON as stdout; --plot writes the figure.
TEST_F(EvalCli, writes_the_report_and_the_plot_when_asked) {
  write_line_files();
  const fs::path report = tmp_.path() / "out" / "r.json";
  const fs::path plot = tmp_.path() / "p.png";
  fs::create_directories(report.parent_path());
  ASSERT_EQ(run("--planned " + planned_ + " --actual " + actual_ + " --report " +
                report.string() + " --plot " + plot.string()), 0) << err_;
  EXPECT_EQ(slurp(report), out_);
  const cv::Mat img = cv::imread(plot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, airpath::eval::PlotFrame::kWidthPx);
  EXPECT_EQ(img.rows, airpath::eval::PlotFrame::kHeightPx);
}

// Bad input: one line "airpath eval: FILE:LINE: problem" and exit code 2.
TEST_F(EvalCli, rejects_bad_input_with_one_line_and_exit_code_2) {
  write_line_files();
  const std::string bad = tmp_.file("bad.csv", "t_s,x_m,y_m\n0,1,2\n1,oops,2\n");
  EXPECT_EQ(run("--planned " + planned_ + " --actual " + bad), 2);
  EXPECT_EQ(err_, "airpath eval: " + bad + ":3: 'oops' is not a number (column x_m)\n");
  EXPECT_EQ(out_, "");

  const std::string headerless = tmp_.file("nohdr.csv", "0,0\n1,0\n");
  EXPECT_EQ(run("--planned " + headerless + " --actual " + actual_), 2);
  EXPECT_EQ(err_.rfind("airpath eval: " + headerless + ":1: the header has no column 'x_m'", 0),
            0u) << err_;

  const std::string empty = tmp_.file("empty.csv", "x_m,y_m\n");
  EXPECT_EQ(run("--planned " + planned_ + " --actual " + empty), 2);
  EXPECT_EQ(err_, "airpath eval: " + empty + ":1: no samples after the header\n");

  EXPECT_EQ(run("--planned " + planned_ + " --actual /nonexistent/A.csv"), 2);
  EXPECT_EQ(err_, "airpath eval: /nonexistent/A.csv: cannot open for reading\n");

  EXPECT_EQ(run("--planned " + planned_), 2);
  EXPECT_NE(err_.find("--actual is required"), std::string::npos) << err_;
  EXPECT_EQ(err_.rfind("airpath eval: ", 0), 0u);
}

// An output that cannot be written is a failure (exit 1) naming the file; nothing on stdout.
TEST_F(EvalCli, fails_with_exit_code_1_when_an_output_cannot_be_written) {
  write_line_files();
  EXPECT_EQ(run("--planned " + planned_ + " --actual " + actual_ +
                " --report /nonexistent/r.json"), 1);
  EXPECT_NE(err_.find("cannot write '/nonexistent/r.json'"), std::string::npos) << err_;
  EXPECT_EQ(out_, "");
}

TEST_F(EvalCli, help_exits_0) {
  EXPECT_EQ(run("--help"), 0);
  EXPECT_NE(out_.find("--planned"), std::string::npos);
}
