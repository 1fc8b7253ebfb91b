// Copyright 2026 airpath developers. Apache-2.0.
// Spline fit and evaluation benchmark (run through tools/bench_spline): time per point for
// n = 10^3..10^6 data points, the scaling exponent fitted to the measured times, and, with
// --python (an interpreter that has scipy), scipy's make_interp_spline on the same points timed
// by bench_spline_scipy.py right before each of our own measurements, the speed-up over it and
// the largest difference between the two sets of control points.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "airpath_planning/spline_core.hpp"

namespace {

using airpath::planning::CubicBSpline;
using airpath::planning::Parametrisation;
using airpath::planning::Vec2;

// Evaluation results go here so the compiler cannot drop the timed loop.
volatile double g_sink = 0.0;

// The gesture-like test curve; bench_spline_scipy.py computes the same formula.
std::vector<Vec2> make_points(size_t count) {
  std::vector<Vec2> d(count);
  for (size_t k = 0; k < count; ++k) {
    const double x = static_cast<double>(k);
    d[k] = {0.01 * x + 0.3 * std::sin(0.05 * x) + 0.1 * std::sin(0.61 * x),
            0.5 * std::cos(0.031 * x) + 0.1 * std::cos(0.73 * x)};
  }
  return d;
}

// What bench_spline_scipy.py measured for one n.
struct ScipyResult {
  double fit_s = 0.0;
  double eval_s = 0.0;
  std::vector<std::pair<size_t, Vec2>> control;  // (index, control point)
};

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return out + "'";
}

// Runs bench_spline_scipy.py for one size; it prints "n fit_s eval_s index:x:y ...".
ScipyResult run_scipy(const std::string& python, const std::string& script, size_t n,
                      int repeats, const std::string& param) {
  const std::string cmd = shell_quote(python) + " " + shell_quote(script) + " --sizes " +
                          std::to_string(n) + " --repeats " + std::to_string(repeats) +
                          " --param " + shell_quote(param);
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    throw std::runtime_error("cannot run " + cmd);
  }
  std::string text;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) {
    text += buf;
  }
  const int status = pclose(pipe);
  std::istringstream fields(text);
  size_t got_n = 0;
  ScipyResult r;
  if (status != 0 || !(fields >> got_n >> r.fit_s >> r.eval_s) || got_n != n) {
    throw std::runtime_error("scipy side failed (" + cmd + "): '" + text + "'");
  }
  std::string item;
  while (fields >> item) {
    size_t index = 0;
    Vec2 p;
    if (std::sscanf(item.c_str(), "%zu:%lf:%lf", &index, &p.x, &p.y) == 3) {
      r.control.emplace_back(index, p);
    }
  }
  return r;
}

// CPU time of this process, s. Wall time would count the slices other processes take: on a
// loaded 2-core machine a 30 ms fit is always preempted and a 20 us one rarely, which would
// bend the fitted exponent. Page faults and cache misses still count (they are ours).
double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Best CPU time of at least 'repeats' runs and of as many as fit in 0.3 s.
template <class F>
double best_of(int repeats, F&& f) {
  double best = 1e300;
  double total = 0.0;
  for (int r = 0; r < repeats || (total < 0.3 && r < 1000); ++r) {
    const double start = cpu_s();
    f();
    const double dt = cpu_s() - start;
    best = std::min(best, dt);
    total += dt;
  }
  return best;
}

// Least-squares slope of log(t) over log(n).
double loglog_slope(const std::vector<double>& n, const std::vector<double>& t) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(n.size());
  for (size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]);
    const double y = std::log(t[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Spline fit/evaluation benchmark (use tools/bench_spline)", "bench_spline"};
  std::vector<size_t> sizes{1'000, 10'000, 100'000, 1'000'000};
  int repeats = 5;
  std::string python;
  std::string script;
  std::string param_text = "chord";
  app.add_option("--sizes", sizes, "numbers of data points")->delimiter(',');
  app.add_option("--repeats", repeats, "minimum timed runs per size (the best is reported)");
  app.add_option("--param", param_text, "uniform, chord or centripetal");
  app.add_option("--python", python, "python interpreter with scipy (no scipy comparison without)");
  app.add_option("--scipy-script", script, "bench_spline_scipy.py")->needs("--python");
  CLI11_PARSE(app, argc, argv);
  if (sizes.size() < 2 || repeats < 1) {
    std::fprintf(stderr, "bench_spline: need at least two sizes and one repeat\n");
    return 2;
  }
  Parametrisation param;
  try {
    param = airpath::planning::parse_parametrisation(param_text);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_spline: %s\n", e.what());
    return 2;
  }
  if (!python.empty() && script.empty()) {
    std::fprintf(stderr, "bench_spline: --python needs --scipy-script\n");
    return 2;
  }
  const bool with_scipy = !python.empty();

  std::printf("natural cubic B-spline, %s parameters, best of >= %d runs and >= 0.3 s per size "
              "(process CPU time)%s\n", param_text.c_str(), repeats,
              with_scipy ? "; scipy timed just before us at each size" : "");
  std::printf("fit = parameters + knots + tridiagonal solve (scipy: given the parameters); "
              "eval = C(u) at n sorted parameters\n\n");
  std::printf("%9s %11s %11s", "n", "fit ns/pt", "eval ns/pt");
  if (with_scipy) {
    std::printf(" %13s %14s %10s %10s %10s", "scipy fit ns", "scipy eval ns", "fit x", "eval x",
                "max|dP|");
  }
  std::printf("\n");
  std::vector<double> ns, fit_times, eval_times;
  double ratio_at_largest = 0.0;
  for (const size_t n : sizes) {
    std::optional<ScipyResult> scipy;
    if (with_scipy) {
      try {
        scipy = run_scipy(python, script, n, repeats, param_text);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_spline: %s\n", e.what());
        return 1;
      }
    }
    const std::vector<Vec2> points = make_points(n);
    CubicBSpline spline = CubicBSpline::interpolate(points, param);
    const double fit_s =
      best_of(repeats, [&] { spline = CubicBSpline::interpolate(points, param); });
    const double u0 = spline.start_parameter();
    const double u1 = spline.end_parameter();
    std::vector<double> u(n);
    for (size_t j = 0; j < n; ++j) {
      u[j] = u0 + (u1 - u0) * (static_cast<double>(j) + 0.5) / static_cast<double>(n);
    }
    const double eval_s = best_of(repeats, [&] {
      // Allocated (not zero-filled) in the timed part, as numpy allocates scipy's result.
      const auto c = std::make_unique_for_overwrite<Vec2[]>(n);
      spline.positions(u, {c.get(), n});
      g_sink = c[n / 2].x;
    });
    const double per = 1e9 / static_cast<double>(n);
    std::printf("%9zu %11.2f %11.2f", n, fit_s * per, eval_s * per);
    if (scipy) {
      double diff = 0.0;
      for (const auto& [index, p] : scipy->control) {
        const Vec2 q = spline.control_points().at(index);
        diff = std::max(diff, std::max(std::abs(p.x - q.x), std::abs(p.y - q.y)));
      }
      std::printf(" %13.2f %14.2f %10.1f %10.1f %10.1e", scipy->fit_s * per, scipy->eval_s * per,
                  scipy->fit_s / fit_s, scipy->eval_s / eval_s, diff);
      if (n == sizes.back()) {
        ratio_at_largest = scipy->fit_s / fit_s;
      }
    }
    std::printf("\n");
    ns.push_back(static_cast<double>(n));
    fit_times.push_back(fit_s);
    eval_times.push_back(eval_s);
  }
  const double fit_exponent = loglog_slope(ns, fit_times);
  std::printf("\nscaling exponent (log-log least squares of the times over the sizes): "
              "fit %.3f (target <= 1.1: %s), eval %.3f\n", fit_exponent,
              fit_exponent <= 1.1 ? "met" : "NOT met", loglog_slope(ns, eval_times));
  if (ratio_at_largest > 0.0) {
    std::printf("fit speed-up over scipy make_interp_spline at n = %zu: %.1fx "
                "(target >= 10x): %s\n",
                sizes.back(), ratio_at_largest, ratio_at_largest >= 10.0 ? "met" : "NOT met");
  }
  return 0;
}
