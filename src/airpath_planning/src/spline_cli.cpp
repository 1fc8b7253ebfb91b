// Copyright 2026 airpath developers. Apache-2.0.
// `airpath spline`: fits the planner's spline to a CSV of points and writes samples of it.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "airpath_planning/arc_length_core.hpp"
#include "airpath_planning/point_csv.hpp"
#include "airpath_planning/spline_core.hpp"
#include "airpath_planning/trajectory_core.hpp"

namespace {

using namespace airpath::planning;  // NOLINT(build/namespaces): a small program

constexpr int kExitBadInput = 2;
constexpr double kDefaultTrajectoryStep_m = 0.005;

struct Options {
  std::string in;
  std::string out;
  std::string param{to_string(kDefaultParametrisation)};
  std::optional<unsigned> samples_per_segment;
  std::optional<double> step;
  bool trajectory = false;
  std::optional<double> v_max;
};

// Thrown for every problem the user can fix; main() prints it as one line and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void write_curve(std::ostream& out, const CubicBSpline& spline, const Options& o) {
  out << "t,x,y\n";
  const auto row = [&out](double u, Vec2 p) {
    out << format_double(u) << ',' << format_double(p.x) << ',' << format_double(p.y) << '\n';
  };
  if (o.step) {
    const ArcLengthTable table(spline);
    for (const PathSample& p : resample_by_arc_length(table, *o.step)) {
      row(p.u, {p.x_m, p.y_m});
    }
    return;
  }
  const unsigned k = o.samples_per_segment.value_or(10);
  const auto u = spline.parameters();
  for (size_t seg = 0; seg + 1 < u.size(); ++seg) {
    for (unsigned j = 0; j < k; ++j) {
      // j = 0 is exactly u_seg, so with uniform parameters the data rows sit at t = 0, 1, ...
      const double t = j == 0 ? u[seg] : u[seg] + (u[seg + 1] - u[seg]) * j / k;
      row(t, spline.evaluate_in_span(seg + 3, t).position);
    }
  }
  row(u.back(), spline.position(u.back()));
}

void write_trajectory(std::ostream& out, const CubicBSpline& spline, const Options& o) {
  TrajectoryLimits limits;
  if (o.v_max) {
    limits.v_max_m_s = *o.v_max;
  }
  try {
    limits.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--v-max: ") + e.what());
  }
  const ArcLengthTable table(spline);
  const auto path = resample_by_arc_length(table, o.step.value_or(kDefaultTrajectoryStep_m));
  out << "s_m,t_s,x_m,y_m,yaw_rad,kappa_1_m,v_m_s\n";
  for (const TrajectorySample& q : time_parametrise(path, limits)) {
    out << format_double(q.s_m) << ',' << format_double(q.t_s) << ',' << format_double(q.x_m)
        << ',' << format_double(q.y_m) << ',' << format_double(q.yaw_rad) << ','
        << format_double(q.kappa_1_m) << ',' << format_double(q.v_m_s) << '\n';
  }
}

int run(const Options& o) {
  Parametrisation param;
  try {
    param = parse_parametrisation(o.param);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--param: ") + e.what());
  }
  if (o.step && !(*o.step > 0.0)) {
    throw UsageError("--step must be a positive arc length");
  }
  if (o.samples_per_segment && *o.samples_per_segment < 1) {
    throw UsageError("--samples-per-segment must be at least 1");
  }
  if (o.trajectory && o.samples_per_segment) {
    throw UsageError("--trajectory samples by arc length: use --step S, not --samples-per-segment");
  }
  if (o.v_max && !o.trajectory) {
    throw UsageError("--v-max applies only with --trajectory");
  }

  std::ifstream in(o.in);
  if (!in) {
    throw UsageError("cannot open '" + o.in + "' for reading");
  }
  PointTable table;
  try {
    table = read_points_csv(in, o.in);
  } catch (const CsvError& e) {
    throw UsageError(e.what());
  }
  std::optional<CubicBSpline> spline;
  try {
    spline = CubicBSpline::interpolate(table.points, param);
  } catch (const SplineInputError& e) {
    throw UsageError(o.in + ": " + e.what());
  }

  std::ofstream file;
  if (o.out != "-") {
    file.open(o.out);
    if (!file) {
      throw UsageError("cannot open '" + o.out + "' for writing");
    }
  }
  std::ostream& out = o.out == "-" ? std::cout : file;
  if (o.trajectory) {
    write_trajectory(out, *spline, o);
  } else {
    write_curve(out, *spline, o);
  }
  out.flush();
  if (!out) {
    std::cerr << "airpath spline: writing '" << o.out << "' failed\n";
    return 1;
  }
  const size_t merged = table.points.size() - spline->data_points().size();
  std::cerr << "airpath spline: " << table.points.size() << " points";
  if (merged > 0) {
    std::cerr << " (" << merged << " repeated, merged)";
  }
  if (table.skipped_empty > 0) {
    std::cerr << ", " << table.skipped_empty << " empty rows skipped";
  }
  std::cerr << ", " << to_string(param) << " parameters -> " << (o.out == "-" ? "stdout" : o.out)
            << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fits the planner's natural cubic B-spline through x,y points and writes samples "
               "of it: t,x,y (t = spline parameter) or, with --trajectory, the timed trajectory.",
               "airpath spline"};
  Options o;
  app.add_option("--in", o.in, "CSV of x,y rows (a header naming x and y columns is allowed)")
    ->required();
  app.add_option("--out", o.out, "output CSV ('-' for stdout)")->required();
  app.add_option("--param", o.param, "parametrisation: uniform, chord or centripetal")
    ->capture_default_str();
  auto* k = app.add_option("--samples-per-segment", o.samples_per_segment,
                           "samples per spline segment (default 10)");
  auto* s = app.add_option("--step", o.step,
                           "sample at equal arc-length steps of at most S (the data's units; "
                           "with --trajectory metres, default 0.005)");
  k->excludes(s);
  app.add_flag("--trajectory", o.trajectory,
               "treat x,y as metres and write s_m,t_s,x_m,y_m,yaw_rad,kappa_1_m,v_m_s with the "
               "Kobuki's default limits");
  app.add_option("--v-max", o.v_max, "with --trajectory: maximum speed, m/s (default 0.7)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "airpath spline: " << e.what() << " (see airpath spline --help)\n";
    return kExitBadInput;
  }
  try {
    return run(o);
  } catch (const UsageError& e) {
    std::cerr << "airpath spline: " << e.what() << '\n';
    return kExitBadInput;
  }
}
