// Copyright 2026 airpath developers. Apache-2.0.
// Robustness benchmark: worlds drawn with a seed from documented ranges of a real Kobuki and a
// real OptiTrack setup that the follower is not told, x the benchmark paths (the figures and the
// stroke corpus planned by PlannerCore with its corners), x every controller,
// x four ways of setting the follower up: nominal settings, calibrated (`airpath calibrate`'s
// excitation and estimators on the same world), calibrated + online adaptation, online
// adaptation alone. All in the closed loop on simulated time (SimKobukiCore behind the driver
// core, rigid-body poses through pose fusion with the driver's odometry). Prints median, p95 and
// worst of rms_mm and tracking_rms_mm (the evaluator's metrics), the unfinished runs, and
// PASS/FAIL for the targets of issues 17 and 22.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "airpath_calibration/calibration_core.hpp"
#include "airpath_calibration/sim_recording.hpp"
#include "airpath_control/sim_figures.hpp"
#include "airpath_control/sim_loop.hpp"
#include "airpath_eval/evaluator_core.hpp"
#include "airpath_planning/stroke_corpus.hpp"

namespace {

namespace sim = airpath::control::sim;
namespace cal = airpath::calibration;
namespace kobuki = airpath::kobuki;
using airpath::control::FollowerSettings;
using airpath::control::FollowerState;

constexpr double kDeg = std::numbers::pi / 180.0;
/// A run is finished when the follower says so without a reason and the robot rests this close
/// to the goal (the evaluator's default goal_tolerance_m).
constexpr double kGoalToleranceM = 0.01;

/// One world: the truth the follower, the odometry and the fusion are not told.
struct World {
  kobuki::SimKobukiCore::Config robot;
  double body_x_m = 0.0, body_y_m = 0.0, body_yaw_rad = 0.0;
  double mocap_noise_m = 0.0002;
  double mocap_latency_s = 0.004;
};

/// The documented ranges (issue 17): dead time 0.12-0.30 s, jitter up to 20 ms, lag
/// 0.02-0.10 s, wheel scales +-1 %, wheel base +-3 mm, slip 0-3 %, pivot up to 30 mm, heading
/// offset up to 3 deg, mocap noise 0.1-0.3 mm, mocap latency 3-10 ms; uniform in each.
World draw(uint32_t seed) {
  std::mt19937 rng(seed);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  World w;
  w.robot.latency_s = u(0.12, 0.30);
  w.robot.latency_jitter_s = u(0.0, 0.02);
  w.robot.wheel_lag_s = u(0.02, 0.10);
  w.robot.left_wheel_scale = 1.0 + u(-0.01, 0.01);
  w.robot.right_wheel_scale = 1.0 + u(-0.01, 0.01);
  w.robot.wheel_base_m = kobuki::kWheelBaseM + u(-0.003, 0.003);
  w.robot.slip_fraction = u(0.0, 0.03);
  w.robot.seed = seed;
  const double r = u(0.0, 0.03);
  const double a = u(-std::numbers::pi, std::numbers::pi);
  w.body_x_m = r * std::cos(a);
  w.body_y_m = r * std::sin(a);
  w.body_yaw_rad = u(-3.0, 3.0) * kDeg;
  w.mocap_noise_m = u(0.0001, 0.0003);
  w.mocap_latency_s = u(0.003, 0.010);
  return w;
}

/// What the follower, the driver's odometry and the fusion are set up with.
struct Tuning {
  double latency_s = airpath::control::ActuatorModel{}.latency_s;
  double lag_s = airpath::control::ActuatorModel{}.lag_s;
  kobuki::OdometryCore::Config odometry;
  double body_x_m = 0.0, body_y_m = 0.0, body_yaw_rad = 0.0;
  double mocap_latency_s = 0.0;
};

/// `airpath calibrate` on this world (its excitation and estimators, on simulated time).
std::optional<Tuning> calibrate(const World& w, uint32_t seed, std::string& error) {
  cal::SimWorld sw;
  sw.robot = w.robot;
  sw.body_to_base_x_m = w.body_x_m;
  sw.body_to_base_y_m = w.body_y_m;
  sw.body_to_base_yaw_rad = w.body_yaw_rad;
  sw.mocap_noise_m = w.mocap_noise_m;
  sw.mocap_heading_noise_rad = 2.5 * w.mocap_noise_m;
  sw.seed = seed;
  const cal::Excitation ex({});
  cal::Nominal n;
  n.tick_to_m = kobuki::kTickToM;
  try {
    const cal::CalibrationResult r = cal::estimate(cal::record_excitation(sw, ex), ex, n);
    Tuning t;
    t.latency_s = r.latency_s.value;
    t.lag_s = r.wheel_lag_s.value;
    t.odometry.left_wheel_scale = r.left_wheel_scale.value;
    t.odometry.right_wheel_scale = r.right_wheel_scale.value;
    t.odometry.wheel_base_m = r.wheel_base_m.value;
    t.odometry.gyro_scale = r.gyro_scale.value;
    t.body_x_m = r.body_to_base_x_m.value;
    t.body_y_m = r.body_to_base_y_m.value;
    t.body_yaw_rad = r.body_to_base_yaw_rad.value;
    t.mocap_latency_s = r.mocap_latency_s.value;
    return t;
  } catch (const cal::CalibrationError& e) {
    error = e.what();
    return std::nullopt;
  }
}

struct Score {
  double rms_mm = 0.0;
  double tracking_mm = 0.0;
  bool finished = false;
  std::string why;  ///< why it did not finish
};

Score run(const World& w, const Tuning& t, const std::string& controller, bool adapt,
          const sim::CorneredTrajectory& plan, uint32_t seed) {
  const auto& traj = plan.samples;
  FollowerSettings fs;
  fs.controller = controller;
  fs.predict = controller != "seed_arc";
  fs.adapt_latency = adapt;
  fs.actuator.latency_s = std::clamp(t.latency_s, fs.adapt.min_latency_s, fs.adapt.max_latency_s);
  fs.actuator.lag_s = t.lag_s;
  sim::LoopSettings loop;
  loop.robot = w.robot;
  loop.driver.odometry = t.odometry;
  loop.mocap.noise_m = w.mocap_noise_m;
  loop.mocap.heading_noise_rad = 2.5 * w.mocap_noise_m;
  loop.mocap.latency_s = w.mocap_latency_s;
  loop.mocap.body_to_base_x_m = w.body_x_m;
  loop.mocap.body_to_base_y_m = w.body_y_m;
  loop.mocap.body_to_base_yaw_rad = w.body_yaw_rad;
  loop.fusion = true;
  loop.fusion_config.body_to_base = {t.body_x_m, t.body_y_m, t.body_yaw_rad};
  loop.fusion_config.mocap_latency_s = t.mocap_latency_s;
  loop.seed = seed;
  // The corpus's longest plans (the spiral, 7.9 m) take over a minute: twice the plan bounds a
  // run.
  const sim::PathRun r =
    sim::run_path(fs, loop, traj, std::max(120.0, 2.0 * traj.back().t_s), plan.corners);
  std::vector<airpath::eval::PlannedSample> planned;
  for (const auto& q : traj) {
    planned.push_back({q.s_m, q.t_s, q.x_m, q.y_m, q.yaw_rad, q.kappa_1_m, q.v_m_s});
  }
  for (const auto& c : plan.corners) {
    planned[c.index].corner = true;
  }
  std::vector<airpath::eval::ActualSample> actual;
  for (size_t i = 0; i < r.trace.size(); ++i) {
    actual.push_back({r.trace_t_s[i], r.trace[i].x, r.trace[i].y, r.trace_yaw_rad[i], 0});
  }
  const airpath::eval::PathMetrics m = airpath::eval::path_metrics(planned, actual, true);
  Score s;
  s.rms_mm = m.rms_mm;
  s.tracking_mm = m.tracking_rms_mm.value_or(NAN);
  s.finished = r.state == FollowerState::kFinished && r.reason.empty() &&
               r.goal_error_m <= kGoalToleranceM;
  if (!s.finished) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%s%s, goal error %.1f mm", to_string(r.state),
                  r.reason.empty() ? "" : ": ", r.reason.c_str(), r.goal_error_m * 1e3);
    s.why = buf;
  }
  return s;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) {
    return NAN;
  }
  std::sort(v.begin(), v.end());
  const double x = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<size_t>(x);
  const double f = x - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] + f * (v[i + 1] - v[i]) : v[i];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Closed-loop robustness benchmark: worlds unlike the follower's model, nominal vs "
               "calibrated vs online adaptation"};
  int worlds = 50;
  uint32_t seed = 1;
  bool quick = false;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--worlds", worlds, "worlds drawn")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the first world (world i: seed + i)");
  app.add_option("--jobs", jobs, "threads")->check(CLI::PositiveNumber);
  app.add_flag("--quick", quick,
               "3 worlds, the gentle and high-jerk paths and the corpus's digit_2 (smoke test)");
  bool corpus = true;
  app.add_flag("--corpus,!--no-corpus", corpus,
               "also the stroke corpus, planned by PlannerCore (default: on)");
  CLI11_PARSE(app, argc, argv);
  if (quick) {
    worlds = 3;
  }
  std::vector<sim::Figure> figures = sim::figures();
  if (quick) {
    figures.resize(2);
  }
  const std::vector<std::string> controllers{"seed_arc", "pure_pursuit", "tracking"};
  struct Mode {
    std::string name;
    bool calibrated;
    bool adapt;
  };
  const std::vector<Mode> modes{{"nominal", false, false},
                                {"calibrated", true, false},
                                {"calibrated+adaptive", true, true},
                                {"adaptive", false, true}};
  airpath::planning::TrajectoryLimits limits;
  limits.v_max_m_s = 0.3;
  struct Path {
    std::string name;
    std::string group;  ///< "gentle", "high_jerk", "drawn" (figures) or "corpus"
    sim::CorneredTrajectory traj;
  };
  std::vector<Path> paths;
  for (const auto& f : figures) {
    const std::string group = f.name == "gentle" || f.name == "high_jerk" ? f.name : "drawn";
    paths.push_back({f.name, group, {sim::make_trajectory(f.points, limits), {}}});
  }
  if (corpus) {
    for (const auto& stroke : airpath::planning::make_corpus()) {
      if (quick && stroke.name != "digit_2") {
        continue;
      }
      const auto plan = airpath::planning::plan_corpus_stroke(stroke, limits);
      paths.push_back({stroke.name, "corpus", {plan.trajectory, plan.corners}});
    }
  }

  // Key: group, controller, mode -> scores over worlds (and paths of the group).
  struct Cell {
    std::vector<double> rms, tracking;
    int runs = 0, unfinished = 0;
  };
  std::map<std::tuple<std::string, std::string, std::string>, Cell> cells;
  // Seed_arc's rms per world and group, to compare with on the same worlds.
  std::map<std::pair<std::string, int>, double> seed_rms;
  std::map<std::tuple<std::string, std::string, int>, double> mode_rms;  // group,controller/mode
  // Corpus strokes, calibrated + adaptive: rms per stroke and controller over the worlds.
  std::map<std::pair<std::string, std::string>, std::vector<double>> corpus_rms;
  std::vector<std::string> calibration_errors;
  std::vector<std::string> unfinished_calibrated;  // the calibrated modes' unfinished runs
  struct CalError {
    std::vector<double> latency_ms, lag_ms, pivot_mm, heading_deg, scale_pct, base_mm;
  } cal_error;
  std::mutex mu;
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < worlds; i = next++) {
      const uint32_t wseed = seed + static_cast<uint32_t>(i);
      const World w = draw(wseed);
      std::string err;
      const std::optional<Tuning> calibrated = calibrate(w, wseed, err);
      {
        std::lock_guard lock(mu);
        if (!calibrated) {
          calibration_errors.push_back("world " + std::to_string(i) + ": " + err);
        } else {
          const double grip = 1.0 - w.robot.slip_fraction;
          cal_error.latency_ms.push_back(std::abs(calibrated->latency_s - w.robot.latency_s) * 1e3);
          cal_error.lag_ms.push_back(std::abs(calibrated->lag_s - w.robot.wheel_lag_s) * 1e3);
          cal_error.pivot_mm.push_back(std::hypot(calibrated->body_x_m - w.body_x_m,
                                                  calibrated->body_y_m - w.body_y_m) * 1e3);
          cal_error.heading_deg.push_back(std::abs(calibrated->body_yaw_rad - w.body_yaw_rad) / kDeg);
          cal_error.scale_pct.push_back(
            100.0 * std::max(std::abs(calibrated->odometry.left_wheel_scale / (w.robot.left_wheel_scale * grip) - 1.0),
                             std::abs(calibrated->odometry.right_wheel_scale / (w.robot.right_wheel_scale * grip) - 1.0)));
          cal_error.base_mm.push_back(std::abs(calibrated->odometry.wheel_base_m - w.robot.wheel_base_m) * 1e3);
        }
      }
      for (size_t p = 0; p < paths.size(); ++p) {
        for (const auto& c : controllers) {
          for (const Mode& m : modes) {
            if (c == "seed_arc" && m.adapt) {
              continue;  // the seed's law does not predict: adaptation changes nothing
            }
            const Tuning t = m.calibrated && calibrated ? *calibrated : Tuning{};
            const Score s = run(w, t, c, m.adapt, paths[p].traj, wseed);
            std::lock_guard lock(mu);
            Cell& cell = cells[{paths[p].group, c, m.name}];
            cell.rms.push_back(s.rms_mm);
            cell.tracking.push_back(s.tracking_mm);
            ++cell.runs;
            cell.unfinished += s.finished ? 0 : 1;
            if (!s.finished && m.calibrated && c != "seed_arc") {
              unfinished_calibrated.push_back("world " + std::to_string(i) + " " + paths[p].name +
                                              " " + c + " " + m.name + ": " + s.why);
            }
            if (c == "seed_arc" && m.name == "calibrated") {
              seed_rms[{paths[p].name, i}] = s.rms_mm;
            }
            if (m.name == "calibrated+adaptive") {
              mode_rms[{paths[p].name, c, i}] = s.rms_mm;
              if (paths[p].group == "corpus") {
                corpus_rms[{paths[p].name, c}].push_back(s.rms_mm);
              }
            }
          }
        }
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min(jobs, worlds); ++j) {
    threads.emplace_back(worker);
  }
  for (auto& t : threads) {
    t.join();
  }

  std::printf("%d worlds (seed %u..%u) x %zu paths; trajectory v_max 0.30 m/s; the follower, the "
              "odometry and the fusion assume the nominal Kobuki (0.1 s dead time, 0.04 s lag, "
              "230 mm base) and a rigid body on base_link unless calibrated\n",
              worlds, seed, seed + static_cast<uint32_t>(worlds) - 1, paths.size());
  if (!calibration_errors.empty()) {
    std::printf("calibration failed in %zu world(s) (nominal settings used there):\n",
                calibration_errors.size());
    for (const auto& e : calibration_errors) {
      std::printf("  %s\n", e.c_str());
    }
  }
  std::printf("calibration error over the worlds (median / worst): dead time %.2f / %.2f ms, "
              "lag %.2f / %.2f ms, wheel scale %.3f / %.3f %%, base %.3f / %.3f mm, pivot "
              "%.3f / %.3f mm, heading %.3f / %.3f deg\n",
              quantile(cal_error.latency_ms, 0.5), quantile(cal_error.latency_ms, 1.0),
              quantile(cal_error.lag_ms, 0.5), quantile(cal_error.lag_ms, 1.0),
              quantile(cal_error.scale_pct, 0.5), quantile(cal_error.scale_pct, 1.0),
              quantile(cal_error.base_mm, 0.5), quantile(cal_error.base_mm, 1.0),
              quantile(cal_error.pivot_mm, 0.5), quantile(cal_error.pivot_mm, 1.0),
              quantile(cal_error.heading_deg, 0.5), quantile(cal_error.heading_deg, 1.0));
  std::printf("\n%-12s %-13s %-20s %27s %30s %12s\n", "paths", "controller", "mode",
              "rms_mm med / p95 / worst", "tracking_rms_mm med / p95 / worst", "unfinished");
  for (const std::string g : {"gentle", "high_jerk", "drawn", "corpus"}) {
    for (const auto& c : controllers) {
      for (const Mode& m : modes) {
        const auto it = cells.find({g, c, m.name});
        if (it == cells.end()) {
          continue;
        }
        const Cell& cell = it->second;
        std::printf("%-12s %-13s %-20s %8.3f / %7.3f / %7.3f %9.1f / %8.1f / %8.1f %6d / %d\n",
                    g.c_str(), c.c_str(), m.name.c_str(), quantile(cell.rms, 0.5),
                    quantile(cell.rms, 0.95), quantile(cell.rms, 1.0),
                    quantile(cell.tracking, 0.5), quantile(cell.tracking, 0.95),
                    quantile(cell.tracking, 1.0), cell.unfinished, cell.runs);
      }
    }
  }

  for (const auto& u : unfinished_calibrated) {
    std::printf("unfinished: %s\n", u.c_str());
  }

  // Targets (calibrated + adaptive, the 50 Hz laws).
  std::printf("\ntargets, calibrated + adaptive:\n");
  bool all = true;
  auto check = [&](bool ok, const std::string& text) {
    std::printf("  %s %s\n", ok ? "PASS" : "FAIL", text.c_str());
    all = all && ok;
  };
  for (const std::string c : {"pure_pursuit", "tracking"}) {
    for (const auto& [g, med, p95] : {std::tuple<std::string, double, double>{"gentle", 1.0, 2.0},
                                      {"high_jerk", 2.0, 4.0}}) {
      const auto it = cells.find({g, c, "calibrated+adaptive"});
      if (it == cells.end()) {
        continue;
      }
      char buf[200];
      std::snprintf(buf, sizeof buf, "%-12s %-10s %-12s median %.3f mm <= %.1f, p95 %.3f mm <= %.1f",
                    c.c_str(), g.c_str(), "", quantile(it->second.rms, 0.5), med,
                    quantile(it->second.rms, 0.95), p95);
      check(quantile(it->second.rms, 0.5) <= med && quantile(it->second.rms, 0.95) <= p95, buf);
    }
    int unfinished = 0;
    for (const auto& [key, cell] : cells) {
      if (std::get<1>(key) == c && std::get<2>(key) == "calibrated+adaptive") {
        unfinished += cell.unfinished;
      }
    }
    check(unfinished == 0, c + ": no unfinished run (" + std::to_string(unfinished) + ")");
    // At least 5x lower than seed_arc (calibrated) on the same worlds: the median ratio.
    std::vector<double> ratios;
    for (const auto& [key, rms] : mode_rms) {
      if (std::get<1>(key) == c) {
        const auto s = seed_rms.find({std::get<0>(key), std::get<2>(key)});
        if (s != seed_rms.end() && rms > 0.0) {
          ratios.push_back(s->second / rms);
        }
      }
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s: %.1fx lower than seed_arc on the same worlds (median "
                  "ratio, worst %.1fx) >= 5x", c.c_str(), quantile(ratios, 0.5),
                  quantile(ratios, 0.0));
    check(quantile(ratios, 0.5) >= 5.0, buf);
    // Issue 22: every corpus stroke after calibration, the median over the worlds.
    for (const auto& [key, rms] : corpus_rms) {
      if (key.second == c) {
        std::snprintf(buf, sizeof buf, "%-12s %-10s median %.3f mm <= 2.0 (p95 %.3f, worst "
                      "%.3f)", c.c_str(), key.first.c_str(), quantile(rms, 0.5),
                      quantile(rms, 0.95), quantile(rms, 1.0));
        check(quantile(rms, 0.5) <= 2.0, buf);
      }
    }
  }
  std::printf("%s\n", all ? "all targets met" : "some targets missed");
  return 0;
}
