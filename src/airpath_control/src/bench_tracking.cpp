// Copyright 2026 airpath developers. Apache-2.0.
// Tracking benchmark: every controller on the seed's two path kinds, drawn figures and the
// stroke corpus (airpath_planning/stroke_corpus.hpp, planned by PlannerCore with its corners),
// in the closed loop on the simulated Kobuki (0.1 s dead time, 0.04 s wheel lag, firmware
// acceleration limits, quantised BaseControl and encoders) with mocap-like poses (120 Hz,
// 0.2 mm noise). Prints RMS / max distance of the ground truth to the planned curve, the
// duration, the ratio to seed_arc, and PASS/FAIL for the targets of issues 7 and 22.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "airpath_control/sim_figures.hpp"
#include "airpath_control/sim_loop.hpp"
#include "airpath_planning/stroke_corpus.hpp"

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

/// One benchmark path: a figure's trajectory, or a corpus stroke's plan.
struct Case {
  std::string name;
  sim::CorneredTrajectory traj;
  bool corpus = false;
  double fidelity_rms_mm = 0.0;
  double fidelity_max_mm = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Closed-loop tracking benchmark of the path followers on the simulated Kobuki"};
  int seeds = 5;
  bool quick = false;
  double v_max = 0.3;  // the speed of the comparison in control_spline_vision.md §1.7
  app.add_option("--seeds", seeds, "mocap noise seeds per case (1, 2, ...)")->check(
    CLI::PositiveNumber);
  app.add_flag("--quick", quick,
               "one seed, the seed's two path kinds and the corpus's digit_2 (smoke test)");
  bool corpus = true;
  app.add_flag("--corpus,!--no-corpus", corpus,
               "also the stroke corpus, planned by PlannerCore (default: on)");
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
  std::vector<std::string> only;
  app.add_option("--path", only, "only these paths (names as printed; repeatable)");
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
  std::vector<sim::Figure> figures = sim::figures();
  if (quick) {
    figures.resize(2);
  }
  std::vector<Case> paths;
  for (const sim::Figure& fig : figures) {
    paths.push_back({fig.name, {sim::make_trajectory(fig.points, limits), {}}});
  }
  if (corpus) {
    for (const auto& stroke : airpath::planning::make_corpus()) {
      if (quick && stroke.name != "digit_2") {
        continue;
      }
      const airpath::planning::Plan plan = airpath::planning::plan_corpus_stroke(stroke, limits);
      paths.push_back({stroke.name, {plan.trajectory, plan.corners}, true, plan.fidelity_rms_mm,
                       plan.fidelity_max_mm});
    }
  }
  if (!only.empty()) {
    std::erase_if(paths, [&](const Case& c) {
      return std::find(only.begin(), only.end(), c.name) == only.end();
    });
  }
  std::printf("Simulated Kobuki: latency %.3f s, wheel lag 0.04 s, accel +0.5/-0.6 m/s^2, "
              "+3.5/-4.2 rad/s^2; mocap 120 Hz, 0.2 mm noise; trajectory v_max %.2f m/s; "
              "%d seed(s); poses %s; follower latency_s 0.1 s, %s\n", robot_latency_s, v_max,
              seeds, fusion ? "through the PoseFilter with odometry" : "straight from mocap",
              fixed_latency ? "fixed" : "estimated online");
  for (const Case& fig : paths) {
    const auto& traj = fig.traj.samples;
    double kmax = 0.0;
    for (const auto& q : traj) {
      kmax = std::max(kmax, std::abs(q.kappa_1_m));
    }
    std::printf("  %-13s %.2f m, tightest radius %.3f m, planned %.2f s", fig.name.c_str(),
                traj.back().s_m, 1.0 / kmax, traj.back().t_s);
    if (fig.corpus) {
      std::printf(", corpus stroke at %.1f m: %zu corner(s), fidelity rms %.2f / max %.2f mm",
                  airpath::planning::kCorpusFitSizeM, fig.traj.corners.size(),
                  fig.fidelity_rms_mm, fig.fidelity_max_mm);
    }
    std::printf("\n");
  }
  std::printf("%-13s %-21s %9s %9s %8s %8s %8s %8s\n", "path", "controller", "RMS mm", "max mm",
              "goal mm", "time s", "plan s", "x seed");
  struct Pass {
    std::string text;
    bool ok;
  };
  std::vector<Pass> checks;
  std::vector<std::string> unfinished;  // path, controller, seed: state, reason
  struct Total {
    double sum_rms_mm = 0.0;
    double worst_max_mm = 0.0;
    double time_s = 0.0;
  };
  std::vector<Total> totals(variants.size());
  for (const Case& fig : paths) {
    const auto& traj = fig.traj.samples;
    double seed_rms = 0.0;
    for (size_t vi = 0; vi < variants.size(); ++vi) {
      const Variant& var = variants[vi];
      FollowerSettings fs;
      fs.controller = var.controller;
      fs.predict = var.predict;
      fs.adapt_latency = !fixed_latency;
      double sum_sq = 0.0, max_mm = 0.0, goal_mm = 0.0, dur = 0.0;
      size_t n = 0;
      bool finished = true;
      for (int seed = 1; seed <= seeds; ++seed) {
        sim::LoopSettings loop;
        loop.seed = static_cast<uint32_t>(seed);
        loop.robot.seed = static_cast<uint32_t>(seed);
        loop.fusion = fusion;
        loop.robot.latency_s = robot_latency_s;
        // The corpus's longest plans (the spiral, 7.9 m) take minutes: twice the plan bounds.
        const double max_s = std::max(300.0, 2.0 * traj.back().t_s);
        const sim::PathRun run = sim::run_path(fs, loop, traj, max_s, fig.traj.corners);
        if (run.state != airpath::control::FollowerState::kFinished) {
          finished = false;
          char buf[200];
          std::snprintf(buf, sizeof buf, "%s %s seed %d: %s%s%s after %.1f s, goal error %.1f mm",
                        fig.name.c_str(), var.label.c_str(), seed, to_string(run.state),
                        run.reason.empty() ? "" : ": ", run.reason.c_str(), run.duration_s,
                        run.goal_error_m * 1e3);
          unfinished.push_back(buf);
        }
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
      if (fig.corpus && var.predict) {
        // Issue 22 on every corpus stroke, the nominal world: the 50 Hz laws with prediction.
        const double ratio = dur / traj.back().t_s;
        char buf[200];
        std::snprintf(buf, sizeof buf, "%-10s %-21s RMS %.3f <= 1.0, max %.3f <= 3.0 mm, time "
                      "ratio %.2f <= 1.3, %.1fx lower than seed_arc >= 5x, %s", fig.name.c_str(),
                      var.label.c_str(), rms_mm, max_mm, ratio, seed_rms / rms_mm,
                      finished ? "finished" : "NOT finished");
        checks.push_back({buf, rms_mm <= 1.0 && max_mm <= 3.0 && ratio <= 1.3 &&
                                 seed_rms / rms_mm >= 5.0 && finished});
      }
    }
    if (fig.corpus) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%-10s plan fidelity rms %.3f mm <= 2.0", fig.name.c_str(),
                    fig.fidelity_rms_mm);
      checks.push_back({buf, fig.fidelity_rms_mm <= 2.0});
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
              "than seed_arc; (issue 22) every corpus stroke: RMS <= 1.0 mm, max <= 3.0 mm, "
              "time <= 1.3x planned, >= 5x lower than seed_arc, finished, fidelity <= 2.0 mm\n");
  for (const auto& c : checks) {
    std::printf("%s  %s\n", c.ok ? "PASS" : "FAIL", c.text.c_str());
  }
  for (const auto& u : unfinished) {
    std::printf("note: not FINISHED: %s\n", u.c_str());
  }
  return 0;
}
