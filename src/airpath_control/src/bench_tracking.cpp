// Copyright 2026 airpath developers. Apache-2.0.
// Tracking benchmark: every controller on the seed's two path kinds and drawn figures, in the
// closed loop on the simulated Kobuki (0.1 s dead time, 0.04 s wheel lag, firmware acceleration
// limits, quantised BaseControl and encoders) with mocap-like poses (120 Hz, 0.2 mm noise).
// Prints RMS / max distance of the ground truth to the planned curve, the duration, the ratio
// to seed_arc, and PASS/FAIL for the targets of issue 7.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "airpath_control/sim_figures.hpp"
#include "airpath_control/sim_loop.hpp"

namespace {

using airpath::control::FollowerSettings;
using airpath::control::Vec2;
namespace sim = airpath::control::sim;
namespace kobuki = airpath::kobuki;

struct Variant {
  std::string label;
  std::string controller;
  bool predict;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Closed-loop tracking benchmark of the path followers on the simulated Kobuki"};
  int seeds = 5;
  bool quick = false;
  double v_max = 0.3;  // the speed of the comparison in control_spline_vision.md §1.7
  app.add_option("--seeds", seeds, "mocap noise seeds per case (1, 2, ...)")->check(
    CLI::PositiveNumber);
  app.add_flag("--quick", quick, "one seed, the seed's two path kinds only (smoke test)");
  bool fusion = false;
  app.add_flag("--fusion", fusion,
               "poses through airpath_mocap's PoseFilter with the driver's odometry");
  app.add_option("--v-max", v_max, "trajectory speed limit, m/s")->check(CLI::PositiveNumber);
  bool fixed_latency = false;
  app.add_flag("--fixed-latency", fixed_latency,
               "predict with latency_s as configured, without the online estimate");
  double robot_latency_s = kobuki::SimKobukiCore::Config{}.latency_s;
  app.add_option("--robot-latency", robot_latency_s,
                 "the simulated base's dead time, s (the follower assumes 0.1 s)")
    ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  if (quick) {
    seeds = 1;
  }

  const std::vector<Variant> variants{{"seed_arc 1 Hz", "seed_arc", false},
                                      {"pure_pursuit", "pure_pursuit", true},
                                      {"pure_pursuit no-pred", "pure_pursuit", false},
                                      {"tracking", "tracking", true},
                                      {"tracking no-pred", "tracking", false}};
  airpath::planning::TrajectoryLimits limits;
  limits.v_max_m_s = v_max;
  std::vector<sim::Figure> paths = sim::figures();
  if (quick) {
    paths.resize(2);
  }
  std::printf("Simulated Kobuki: latency %.3f s, wheel lag 0.04 s, accel +0.5/-0.6 m/s^2, "
              "+3.5/-4.2 rad/s^2; mocap 120 Hz, 0.2 mm noise; trajectory v_max %.2f m/s; "
              "%d seed(s); poses %s; follower latency_s 0.1 s, %s\n", robot_latency_s, v_max,
              seeds, fusion ? "through the PoseFilter with odometry" : "straight from mocap",
              fixed_latency ? "fixed" : "estimated online");
  for (const sim::Figure& fig : paths) {
    const auto traj = sim::make_trajectory(fig.points, limits);
    double kmax = 0.0;
    for (const auto& q : traj) {
      kmax = std::max(kmax, std::abs(q.kappa_1_m));
    }
    std::printf("  %-13s %.2f m, tightest radius %.3f m, planned %.2f s\n", fig.name.c_str(),
                traj.back().s_m, 1.0 / kmax, traj.back().t_s);
  }
  std::printf("%-13s %-21s %9s %9s %8s %8s %8s %8s\n", "path", "controller", "RMS mm", "max mm",
              "goal mm", "time s", "plan s", "x seed");
  struct Pass {
    std::string text;
    bool ok;
  };
  std::vector<Pass> checks;
  bool all_finished = true;
  struct Total {
    double sum_rms_mm = 0.0;
    double worst_max_mm = 0.0;
    double time_s = 0.0;
  };
  std::vector<Total> totals(variants.size());
  for (const sim::Figure& fig : paths) {
    const auto traj = sim::make_trajectory(fig.points, limits);
    double seed_rms = 0.0;
    for (size_t vi = 0; vi < variants.size(); ++vi) {
      const Variant& var = variants[vi];
      FollowerSettings fs;
      fs.controller = var.controller;
      fs.predict = var.predict;
      fs.adapt_latency = !fixed_latency;
      double sum_sq = 0.0, max_mm = 0.0, goal_mm = 0.0, dur = 0.0;
      size_t n = 0;
      for (int seed = 1; seed <= seeds; ++seed) {
        sim::LoopSettings loop;
        loop.seed = static_cast<uint32_t>(seed);
        loop.robot.seed = static_cast<uint32_t>(seed);
        loop.fusion = fusion;
        loop.robot.latency_s = robot_latency_s;
        const sim::PathRun run = sim::run_path(fs, loop, traj, 300.0);
        all_finished = all_finished && run.state == airpath::control::FollowerState::kFinished;
        sum_sq += run.deviation.rms_m * run.deviation.rms_m * 1e6 *
                  static_cast<double>(run.deviation.samples);
        n += run.deviation.samples;
        max_mm = std::max(max_mm, run.deviation.max_m * 1e3);
        goal_mm = std::max(goal_mm, run.goal_error_m * 1e3);
        dur += run.duration_s / seeds;
      }
      const double rms_mm = std::sqrt(sum_sq / static_cast<double>(n));
      if (var.controller == "seed_arc") {
        seed_rms = rms_mm;
      }
      totals[vi].sum_rms_mm += rms_mm;
      totals[vi].worst_max_mm = std::max(totals[vi].worst_max_mm, max_mm);
      totals[vi].time_s += dur;
      std::printf("%-13s %-21s %9.3f %9.3f %8.2f %8.2f %8.2f %8.1f\n", fig.name.c_str(),
                  var.label.c_str(), rms_mm, max_mm, goal_mm, dur, traj.back().t_s,
                  seed_rms / rms_mm);
      if (var.controller != "seed_arc" && (fig.name == "gentle" || fig.name == "high_jerk")) {
        const double bound = fig.name == "gentle" ? 1.0 : 2.5;
        char buf[160];
        std::snprintf(buf, sizeof buf, "%-10s %-21s RMS %.3f mm <= %.1f mm", fig.name.c_str(),
                      var.label.c_str(), rms_mm, bound);
        checks.push_back({buf, rms_mm <= bound});
        std::snprintf(buf, sizeof buf, "%-10s %-21s %.1fx lower than seed_arc >= 5x",
                      fig.name.c_str(), var.label.c_str(), seed_rms / rms_mm);
        checks.push_back({buf, seed_rms / rms_mm >= 5.0});
      }
    }
  }
  std::printf("\n%-27s %12s %12s %10s\n", "all paths", "mean RMS mm", "worst max mm",
              "time s");
  for (size_t vi = 0; vi < variants.size(); ++vi) {
    std::printf("%-27s %12.3f %12.3f %10.2f\n", variants[vi].label.c_str(),
                totals[vi].sum_rms_mm / static_cast<double>(paths.size()),
                totals[vi].worst_max_mm, totals[vi].time_s);
  }
  std::printf("\nTargets (issue 7): gentle <= 1.0 mm RMS, high-jerk <= 2.5 mm RMS, >= 5x lower "
              "than seed_arc\n");
  for (const auto& c : checks) {
    std::printf("%s  %s\n", c.ok ? "PASS" : "FAIL", c.text.c_str());
  }
  if (!all_finished) {
    std::printf("note: some runs did not end FINISHED\n");
  }
  return 0;
}
