// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_eval/evaluator_core.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "airpath_eval/plot_core.hpp"
#include "airpath_eval/run_csv.hpp"
#include "airpath_planning/deviation_core.hpp"

namespace airpath::eval {
namespace {

constexpr double kMmPerM = 1000.0;

nlohmann::ordered_json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::vector<Vec2> planned_points(const RunData& run) {
  std::vector<Vec2> points;
  points.reserve(run.planned.size());
  for (const PlannedSample& p : run.planned) {
    points.push_back({p.x_m, p.y_m});
  }
  return points;
}

std::vector<Vec2> actual_points(const RunData& run) {
  std::vector<Vec2> points;
  points.reserve(run.actual.size());
  for (const ActualSample& a : run.actual) {
    points.push_back({a.x_m, a.y_m});
  }
  return points;
}

Report evaluate(const RunData& run) {
  if (run.planned.empty()) {
    throw std::invalid_argument("no planned samples");
  }
  if (run.actual.empty()) {
    throw std::invalid_argument("no actual samples");
  }
  const std::vector<Vec2> planned = planned_points(run);
  const std::vector<Vec2> actual = actual_points(run);
  const planning::Deviation d = planning::deviation(planned, actual);

  Report r;
  r.rms_mm = d.rms_m * kMmPerM;
  r.max_mm = d.max_m * kMmPerM;
  r.mean_mm = d.mean_m * kMmPerM;
  const double first_t_s = run.actual.front().t_s;
  if (run.start_ns != 0 && run.end_ns != 0 && std::isfinite(first_t_s)) {
    r.duration_s = static_cast<double>(run.end_ns - run.start_ns) * 1e-9 - first_t_s;
  } else if (std::isfinite(first_t_s) && std::isfinite(run.actual.back().t_s)) {
    r.duration_s = run.actual.back().t_s - first_t_s;
  }
  const double last_s_m = run.planned.back().s_m;
  r.path_length_m = std::isfinite(last_s_m) ? last_s_m : planning::polyline_length(planned);
  r.actual_length_m = planning::polyline_length(actual);
  const Vec2 goal = planned.back() - actual.back();
  r.goal_error_mm = std::hypot(goal.x, goal.y) * kMmPerM;
  r.samples = d.samples;
  r.controller = run.controller;
  r.settings = run.settings;
  r.trajectory_id = run.trajectory_id;
  r.finished = run.finished;
  r.reason = run.reason;
  r.actual_source = run.actual_source;
  return r;
}

std::string report_json(const Report& r) {
  nlohmann::ordered_json settings = nlohmann::ordered_json::object();
  for (const auto& [key, value] : r.settings) {
    settings[key] = value;
  }
  nlohmann::ordered_json j;
  j["rms_mm"] = r.rms_mm;
  j["max_mm"] = r.max_mm;
  j["mean_mm"] = r.mean_mm;
  j["duration_s"] = optional_json(r.duration_s);
  j["path_length_m"] = r.path_length_m;
  j["actual_length_m"] = r.actual_length_m;
  j["goal_error_mm"] = r.goal_error_mm;
  j["samples"] = r.samples;
  j["controller"] = r.controller;
  j["settings"] = std::move(settings);
  j["trajectory_id"] = r.trajectory_id;
  j["finished"] = r.finished ? nlohmann::ordered_json(*r.finished) : nullptr;
  j["reason"] = r.reason;
  j["actual_source"] = r.actual_source;
  // 'replace': a setting from the follower that is not UTF-8 must not make the report fail.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::filesystem::path run_folder(const std::string& record_dir, size_t run_number,
                                 uint32_t trajectory_id, const std::string& utc_stamp) {
  if (!record_dir.empty()) {
    const std::filesystem::path dir(record_dir);
    return run_number <= 1 ? dir : dir / ("run-" + std::to_string(run_number));
  }
  const std::string name = utc_stamp + "-traj" + std::to_string(trajectory_id);
  std::filesystem::path dir = std::filesystem::path("runs") / name;
  std::error_code ec;
  for (int k = 2; std::filesystem::exists(dir, ec); ++k) {
    dir = std::filesystem::path("runs") / (name + "-" + std::to_string(k));
  }
  return dir;
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw std::runtime_error("cannot write '" + path.string() + "': " + std::strerror(errno));
  }
  out << text;
  out.close();
  if (!out) {
    throw std::runtime_error("cannot write '" + path.string() + "': write failed");
  }
}

void write_run_folder(const std::filesystem::path& dir, const RunData& run, const Report& report) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    throw std::runtime_error("cannot create the run folder '" + dir.string() + "': " +
                             ec.message());
  }
  std::ostringstream planned;
  write_planned_csv(planned, run.planned);
  write_text_file(dir / kPlannedCsv, planned.str());
  std::ostringstream actual;
  write_actual_csv(actual, run.actual);
  write_text_file(dir / kActualCsv, actual.str());
  write_text_file(dir / kReportJson, report_json(report));
  write_plot(dir / kPlotPng, run, report);
}

}  // namespace airpath::eval
