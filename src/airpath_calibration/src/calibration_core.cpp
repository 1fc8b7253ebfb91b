// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_calibration/calibration_core.hpp"

#include <Eigen/Dense>

#include <array>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "airpath_kobuki/driver_core.hpp"
#include "airpath_kobuki/odometry_core.hpp"
#include "airpath_mocap/frames_core.hpp"

namespace airpath::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double x, int precision = 3) {
  std::ostringstream os;
  os.precision(precision);
  os << x;
  return os.str();
}

double wrap(double a) { return kobuki::wrap_angle(a); }

double seconds(int64_t t_ns, int64_t start_ns) {
  return static_cast<double>(t_ns - start_ns) * 1e-9;
}

/// Angles made continuous (no 2 pi jumps between neighbours).
std::vector<double> unwrap(std::vector<double> a) {
  for (size_t i = 1; i < a.size(); ++i) {
    a[i] = a[i - 1] + wrap(a[i] - a[i - 1]);
  }
  return a;
}

/// y at x, linear between the samples of the increasing 't', clamped to the ends.
double interp(const std::vector<double>& t, const std::vector<double>& y, double x) {
  if (x <= t.front()) {
    return y.front();
  }
  if (x >= t.back()) {
    return y.back();
  }
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  const size_t i = static_cast<size_t>(it - t.begin());
  const double f = (x - t[i - 1]) / (t[i] - t[i - 1]);
  return y[i - 1] + f * (y[i] - y[i - 1]);
}

/// Vertex of the parabola through (x0 - h, y0), (x0, y1), (x0 + h, y2), and its curvature
/// (second derivative); the vertex stays within one step of x0.
struct Vertex {
  double x;
  double curvature;
};
Vertex parabola(double x0, double h, double ym, double y0, double yp) {
  const double c = (yp - 2.0 * y0 + ym) / (h * h);
  if (c <= 0.0) {
    return {x0, 0.0};
  }
  const double dx = std::clamp(-(yp - ym) / (2.0 * h * c), -h, h);
  return {x0 + dx, c};
}

/// The time series the estimators work on, in seconds from the excitation's start.
struct Series {
  std::vector<double> odom_t, left_m, right_m, gyro, gyro_rate;
  std::vector<double> mocap_t, mx, my, myaw;
};

Series series_of(const Recording& r, double tick_to_m) {
  Series s;
  int64_t left = 0;
  int64_t right = 0;
  std::vector<double> gyro;
  for (size_t i = 0; i < r.odometry.size(); ++i) {
    const OdometrySample& o = r.odometry[i];
    if (i > 0) {
      left += kobuki::tick_delta(o.left_ticks, r.odometry[i - 1].left_ticks);
      right += kobuki::tick_delta(o.right_ticks, r.odometry[i - 1].right_ticks);
    }
    s.odom_t.push_back(seconds(o.t_ns, r.start_ns));
    s.left_m.push_back(static_cast<double>(left) * tick_to_m);
    s.right_m.push_back(static_cast<double>(right) * tick_to_m);
    gyro.push_back(o.gyro_heading_rad);
    s.gyro_rate.push_back(o.gyro_rate_rad_s);
  }
  s.gyro = unwrap(std::move(gyro));
  std::vector<double> yaw;
  for (const MocapSample& m : r.mocap) {
    s.mocap_t.push_back(seconds(m.t_ns, r.start_ns));
    s.mx.push_back(m.x_m);
    s.my.push_back(m.y_m);
    yaw.push_back(m.yaw_rad);
  }
  s.myaw = unwrap(std::move(yaw));
  return s;
}

/// Robot state averaged over the end of one rest phase.
struct Snapshot {
  double t_s = 0.0;
  double left_m = 0.0, right_m = 0.0, gyro = 0.0;
  double x = 0.0, y = 0.0, yaw = 0.0;
};

/// The dead time and wheel lag fit. The commanded wheel speeds (held between commands) run
/// through the lag on a 1 ms grid and are integrated to travel P(t); the model's travel over a
/// window [t_a, t_b] with dead time L is P(t_b - L) - P(t_a - L), against the encoders'.
class WheelFit {
 public:
  WheelFit(const Recording& r, const Series& s, double wheel_base_m,
           const kobuki::AccelerationLimits& limits, double end_s)
  : series_(s) {
    grid_t0_ = seconds(r.commands.front().t_ns, r.start_ns) - 1.0;
    const double t1 = std::max(end_s, s.odom_t.back());
    const auto n = static_cast<size_t>((t1 - grid_t0_) / kDt) + 2;
    // The firmware's acceleration limiter acts on the held (v, w) every millisecond, as
    // SimKobukiCore and the follower's ActuatorModel do (it turns each 20 ms step of the
    // commands into a short ramp: about 8 ms of apparent delay if it were left out).
    u_left_.assign(n, 0.0);
    u_right_.assign(n, 0.0);
    kobuki::AccelerationLimiter limiter(limits);
    size_t c = 0;
    kobuki::Velocity held;
    for (size_t k = 0; k < n; ++k) {
      const double t = grid_t0_ + static_cast<double>(k) * kDt;
      while (c < r.commands.size() && seconds(r.commands[c].t_ns, r.start_ns) <= t) {
        held = {r.commands[c].v_m_s, r.commands[c].w_rad_s};
        ++c;
      }
      const kobuki::Velocity u = limiter.step(held, kDt);
      u_left_[k] = u.v_m_s - 0.5 * wheel_base_m * u.w_rad_s;
      u_right_[k] = u.v_m_s + 0.5 * wheel_base_m * u.w_rad_s;
    }
    // Non-overlapping windows of 5 feedback periods (100 ms at 50 Hz) within the excitation.
    for (size_t i = 0; i + kWindow < s.odom_t.size(); i += kWindow) {
      if (s.odom_t[i] >= 0.0 && s.odom_t[i + kWindow] <= end_s) {
        windows_.push_back(i);
      }
    }
  }

  size_t windows() const noexcept { return windows_.size(); }

  /// Sum of squared travel residuals (both wheels) for each dead time of 'latencies' at 'lag_s'.
  std::vector<double> costs(double lag_s, const std::vector<double>& latencies) const {
    const std::vector<double> pl = travel(u_left_, lag_s);
    const std::vector<double> pr = travel(u_right_, lag_s);
    std::vector<double> out;
    out.reserve(latencies.size());
    for (const double l : latencies) {
      double j = 0.0;
      for (const size_t i : windows_) {
        const size_t k = i + kWindow;
        const double ml = series_.left_m[k] - series_.left_m[i];
        const double mr = series_.right_m[k] - series_.right_m[i];
        const double el = ml - (at(pl, series_.odom_t[k] - l) - at(pl, series_.odom_t[i] - l));
        const double er = mr - (at(pr, series_.odom_t[k] - l) - at(pr, series_.odom_t[i] - l));
        j += el * el + er * er;
      }
      out.push_back(j);
    }
    return out;
  }

  /// Left wheel speed per window, measured and modelled, for the plot.
  void trace(double lag_s, double latency_s, FitTrace& tr) const {
    const std::vector<double> pl = travel(u_left_, lag_s);
    for (const size_t i : windows_) {
      const size_t k = i + kWindow;
      const double dt = series_.odom_t[k] - series_.odom_t[i];
      tr.t_s.push_back(0.5 * (series_.odom_t[k] + series_.odom_t[i]));
      tr.measured_m_s.push_back((series_.left_m[k] - series_.left_m[i]) / dt);
      tr.model_m_s.push_back(
        (at(pl, series_.odom_t[k] - latency_s) - at(pl, series_.odom_t[i] - latency_s)) / dt);
    }
  }

 private:
  static constexpr double kDt = 0.001;
  static constexpr size_t kWindow = 5;

  /// The travel of a wheel commanded 'u' through a first-order lag (exact for held inputs).
  std::vector<double> travel(const std::vector<double>& u, double lag_s) const {
    std::vector<double> p(u.size(), 0.0);
    const double alpha = lag_s > 0.0 ? 1.0 - std::exp(-kDt / lag_s) : 1.0;
    double y = 0.0;
    for (size_t k = 1; k < u.size(); ++k) {
      const double prev = y;
      y += alpha * (u[k - 1] - y);
      p[k] = p[k - 1] + 0.5 * (prev + y) * kDt;
    }
    return p;
  }
  double at(const std::vector<double>& p, double t) const {
    const double x = (t - grid_t0_) / kDt;
    if (x <= 0.0) {
      return p.front();
    }
    const auto i = static_cast<size_t>(x);
    if (i + 1 >= p.size()) {
      return p.back();
    }
    const double f = x - static_cast<double>(i);
    return p[i] + f * (p[i + 1] - p[i]);
  }

  const Series& series_;
  double grid_t0_ = 0.0;
  std::vector<double> u_left_, u_right_;
  std::vector<size_t> windows_;
};

std::vector<double> range(double lo, double hi, double step) {
  std::vector<double> out;
  for (double x = lo; x <= hi + 1e-12; x += step) {
    out.push_back(x);
  }
  return out;
}

/// Dead time and lag with their uncertainty (Gauss-Newton: cov = 2 s^2 H^-1 of the cost).
void fit_actuator(const WheelFit& fit, const Nominal& nominal, CalibrationResult& out) {
  // Coarse grid: lag in 5 ms, dead time in 2 ms.
  const std::vector<double> lat_coarse =
    range(nominal.min_latency_s, nominal.max_latency_s, 0.002);
  double best = std::numeric_limits<double>::infinity();
  double best_lag = 0.0;
  double best_lat = 0.0;
  for (const double lag : range(0.0, nominal.max_lag_s, 0.005)) {
    const std::vector<double> c = fit.costs(lag, lat_coarse);
    const auto it = std::min_element(c.begin(), c.end());
    if (*it < best) {
      best = *it;
      best_lag = lag;
      best_lat = lat_coarse[static_cast<size_t>(it - c.begin())];
    }
  }
  if (best_lat <= nominal.min_latency_s + 1e-9 || best_lat >= nominal.max_latency_s - 1e-9) {
    throw CalibrationError("the dead time estimate is at its search bound (" + num(best_lat) +
                           " s of " + num(nominal.min_latency_s) + ".." +
                           num(nominal.max_latency_s) +
                           " s): the wheels do not follow the commands as a Kobuki's do");
  }
  if (best_lag >= nominal.max_lag_s - 1e-9) {
    throw CalibrationError("the wheel lag estimate is at its search bound (" +
                           num(nominal.max_lag_s) + " s)");
  }
  // Fine grid around the coarse optimum: lag in 1 ms, dead time in 0.25 ms.
  const double hl = 0.001;
  const double ht = 0.00025;
  const std::vector<double> lags = range(std::max(0.0, best_lag - 0.006), best_lag + 0.006, hl);
  const std::vector<double> lats = range(best_lat - 0.004, best_lat + 0.004, ht);
  std::vector<std::vector<double>> cost;
  for (const double lag : lags) {
    cost.push_back(fit.costs(lag, lats));
  }
  size_t bi = 0;
  size_t bj = 0;
  for (size_t i = 0; i < lags.size(); ++i) {
    for (size_t j = 0; j < lats.size(); ++j) {
      if (cost[i][j] < cost[bi][bj]) {
        bi = i;
        bj = j;
      }
    }
  }
  bi = std::clamp<size_t>(bi, 1, lags.size() - 2);
  bj = std::clamp<size_t>(bj, 1, lats.size() - 2);
  const Vertex vt = parabola(lats[bj], ht, cost[bi][bj - 1], cost[bi][bj], cost[bi][bj + 1]);
  const Vertex vl = parabola(lags[bi], hl, cost[bi - 1][bj], cost[bi][bj], cost[bi + 1][bj]);
  // A zero lag sits at the grid's edge: the parabola's vertex is then clamped to >= 0.
  out.latency_s.value = vt.x;
  out.wheel_lag_s.value = std::max(0.0, vl.x);
  const double n = 2.0 * static_cast<double>(fit.windows());
  const double s2 = cost[bi][bj] / std::max(1.0, n - 2.0);
  const double h_tt = vt.curvature;
  const double h_ll = vl.curvature;
  const double h_tl = (cost[bi + 1][bj + 1] - cost[bi + 1][bj - 1] - cost[bi - 1][bj + 1] +
                       cost[bi - 1][bj - 1]) / (4.0 * ht * hl);
  const double det = h_tt * h_ll - h_tl * h_tl;
  if (det > 0.0) {
    out.latency_s.sigma = std::sqrt(2.0 * s2 * h_ll / det);
    out.wheel_lag_s.sigma = std::sqrt(2.0 * s2 * h_tt / det);
  }
  out.wheel_rms_m_s = std::sqrt(cost[bi][bj] / n) / 0.1;
  // The cost over dead time at the best lag, for the plot.
  out.trace.latency_grid_s = lat_coarse;
  out.trace.latency_cost = fit.costs(out.wheel_lag_s.value, lat_coarse);
  fit.trace(out.wheel_lag_s.value, out.latency_s.value, out.trace);
}

std::vector<Snapshot> snapshots(const Series& s, const Excitation& ex, std::vector<double>& rest_rates) {
  std::vector<Snapshot> out;
  for (const Phase& p : ex.phases()) {
    if (p.kind != PhaseKind::kRest) {
      continue;
    }
    const double a = p.end_s - std::min(0.5, 0.6 * (p.end_s - p.start_s));
    const double b = p.end_s - 0.05;
    Snapshot snap;
    snap.t_s = p.end_s;
    double lmin = std::numeric_limits<double>::infinity();
    double lmax = -lmin;
    double rmin = lmin;
    double rmax = -lmin;
    int n = 0;
    for (size_t i = 0; i < s.odom_t.size(); ++i) {
      if (s.odom_t[i] < a || s.odom_t[i] > b) {
        continue;
      }
      snap.left_m += s.left_m[i];
      snap.right_m += s.right_m[i];
      snap.gyro += s.gyro[i];
      rest_rates.push_back(s.gyro_rate[i]);
      lmin = std::min(lmin, s.left_m[i]);
      lmax = std::max(lmax, s.left_m[i]);
      rmin = std::min(rmin, s.right_m[i]);
      rmax = std::max(rmax, s.right_m[i]);
      ++n;
    }
    if (n < 5) {
      throw CalibrationError("too few odometry samples at rest around t = " + num(p.end_s) +
                             " s of the excitation (" + std::to_string(n) +
                             "): is robot/odometry arriving at 50 Hz?");
    }
    snap.left_m /= n;
    snap.right_m /= n;
    snap.gyro /= n;
    // Two ticks (0.17 mm) of play: the robot must be at rest at the end of every rest phase.
    if (lmax - lmin > 2.5 * 8.53e-5 || rmax - rmin > 2.5 * 8.53e-5) {
      throw CalibrationError("the wheels still turned at the end of the rest at t = " +
                             num(p.end_s) + " s of the excitation: a dead time or lag of more "
                             "than a second, or something pushed the robot");
    }
    int m = 0;
    for (size_t i = 0; i < s.mocap_t.size(); ++i) {
      if (s.mocap_t[i] < a || s.mocap_t[i] > b) {
        continue;
      }
      snap.x += s.mx[i];
      snap.y += s.my[i];
      snap.yaw += s.myaw[i];
      ++m;
    }
    if (m < 5) {
      throw CalibrationError("the rigid body was not tracked at rest around t = " +
                             num(p.end_s) + " s of the excitation (" + std::to_string(m) +
                             " poses): check that Motive tracks it and streams it");
    }
    snap.x /= m;
    snap.y /= m;
    snap.yaw /= m;
    out.push_back(snap);
  }
  return out;
}

/// Every estimate of 'r' with its name, in the order of CalibrationResult.
std::vector<std::pair<const char*, const Estimate*>> estimates(const CalibrationResult& r) {
  return {{"latency_s", &r.latency_s},
          {"wheel_lag_s", &r.wheel_lag_s},
          {"left_wheel_scale", &r.left_wheel_scale},
          {"right_wheel_scale", &r.right_wheel_scale},
          {"wheel_base_m", &r.wheel_base_m},
          {"gyro_scale", &r.gyro_scale},
          {"gyro_bias_rad_s", &r.gyro_bias_rad_s},
          {"body_to_base_x_m", &r.body_to_base_x_m},
          {"body_to_base_y_m", &r.body_to_base_y_m},
          {"body_to_base_yaw_rad", &r.body_to_base_yaw_rad},
          {"mocap_latency_s", &r.mocap_latency_s}};
}

}  // namespace

CalibrationResult estimate(const Recording& r, const Excitation& ex, const Nominal& nominal) {
  if (r.commands.empty()) {
    throw CalibrationError("no command was sent: the excitation did not run");
  }
  if (r.odometry.size() < 50) {
    throw CalibrationError("only " + std::to_string(r.odometry.size()) +
                           " odometry samples: is the Kobuki driver connected (robot/odometry)?");
  }
  if (r.mocap.size() < 50) {
    throw CalibrationError("only " + std::to_string(r.mocap.size()) +
                           " mocap poses of the rigid body: is it tracked and streamed?");
  }
  const Series s = series_of(r, nominal.tick_to_m);
  double wheel_travel = 0.0;
  for (size_t i = 1; i < s.odom_t.size(); ++i) {
    wheel_travel += std::abs(s.left_m[i] - s.left_m[i - 1]) + std::abs(s.right_m[i] - s.right_m[i - 1]);
  }
  if (wheel_travel < 0.05) {
    throw CalibrationError("the wheels did not turn while the excitation was commanded (" +
                           num(wheel_travel * 1000.0) + " mm of encoder travel): are they held, "
                           "or the motors off?");
  }
  CalibrationResult out;
  const WheelFit wheel_fit(r, s, nominal.wheel_base_m, nominal.limits, ex.duration_s());
  fit_actuator(wheel_fit, nominal, out);

  std::vector<double> rest_rates;
  const std::vector<Snapshot> snaps = snapshots(s, ex, rest_rates);
  out.rest_snapshots = static_cast<int>(snaps.size());
  {
    const double mean =
      std::accumulate(rest_rates.begin(), rest_rates.end(), 0.0) / static_cast<double>(rest_rates.size());
    double var = 0.0;
    for (const double x : rest_rates) {
      var += (x - mean) * (x - mean);
    }
    out.gyro_bias_rad_s = {mean, std::sqrt(var / static_cast<double>(rest_rates.size() - 1) /
                                           static_cast<double>(rest_rates.size()))};
  }

  // The motion phases, each between two snapshots.
  std::vector<const Phase*> moves;
  for (const Phase& p : ex.phases()) {
    if (p.kind != PhaseKind::kRest) {
      moves.push_back(&p);
    }
  }
  if (moves.size() + 1 != snaps.size()) {
    throw CalibrationError("the excitation must alternate rests and motions");
  }
  double body_turn = 0.0;
  for (size_t k = 0; k < moves.size(); ++k) {
    if (moves[k]->kind == PhaseKind::kSpin) {
      body_turn += std::abs(snaps[k + 1].yaw - snaps[k].yaw);
    }
  }
  if (body_turn < 1.0) {
    throw CalibrationError("the rigid body turned " + num(body_turn) + " rad while the robot "
                           "spun: is rigid_body_id the robot's, and is it fixed to the robot?");
  }

  // Pivot and wheels, twice: the second pass corrects the pivot for the small circle that
  // base_link itself runs in a spin when the wheels differ (radius v / w).
  double bx = 0.0;
  double by = 0.0;
  double btheta = 0.0;
  double sl = 1.0;
  double sr = 1.0;
  double b = nominal.wheel_base_m;
  for (int pass = 0; pass < 2; ++pass) {
    // p = c_k + R(yaw) a over every spin, a = -(bx, by) (+ the base's own circle).
    std::vector<size_t> spins;
    for (size_t k = 0; k < moves.size(); ++k) {
      if (moves[k]->kind == PhaseKind::kSpin) {
        spins.push_back(k);
      }
    }
    std::vector<std::array<double, 4>> rows;  // spin index, x, y, yaw
    for (size_t j = 0; j < spins.size(); ++j) {
      const size_t k = spins[j];
      const double dl = snaps[k + 1].left_m - snaps[k].left_m;
      const double dr = snaps[k + 1].right_m - snaps[k].right_m;
      const double gl = sl * dl;
      const double gr = sr * dr;
      const double rho = pass == 0 || std::abs(gr - gl) < 1e-9 ? 0.0 : b * (gl + gr) / (2.0 * (gr - gl));
      for (size_t i = 0; i < s.mocap_t.size(); ++i) {
        if (s.mocap_t[i] < snaps[k].t_s || s.mocap_t[i] > snaps[k + 1].t_s) {
          continue;
        }
        // Remove the base's own circle: p + rho R(yaw + btheta) (0, 1).
        const double th = s.myaw[i] + btheta;
        rows.push_back({static_cast<double>(j), s.mx[i] - rho * std::sin(th),
                        s.my[i] + rho * std::cos(th), s.myaw[i]});
      }
    }
    const auto m = static_cast<Eigen::Index>(2 + 2 * spins.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(2 * rows.size()), m);
    Eigen::VectorXd z(static_cast<Eigen::Index>(2 * rows.size()));
    for (size_t i = 0; i < rows.size(); ++i) {
      const auto [j, x, y, yaw] = rows[i];
      const auto r0 = static_cast<Eigen::Index>(2 * i);
      const auto cj = static_cast<Eigen::Index>(2 + 2 * static_cast<size_t>(j));
      A(r0, 0) = std::cos(yaw);
      A(r0, 1) = -std::sin(yaw);
      A(r0, cj) = 1.0;
      A(r0 + 1, 0) = std::sin(yaw);
      A(r0 + 1, 1) = std::cos(yaw);
      A(r0 + 1, cj + 1) = 1.0;
      z(r0) = x;
      z(r0 + 1) = y;
    }
    const Eigen::MatrixXd AtA = A.transpose() * A;
    const Eigen::VectorXd sol = AtA.ldlt().solve(A.transpose() * z);
    const Eigen::VectorXd res = z - A * sol;
    const double s2 = res.squaredNorm() / std::max<double>(1.0, static_cast<double>(res.size() - m));
    const Eigen::MatrixXd cov = s2 * AtA.inverse();
    bx = -sol(0);
    by = -sol(1);
    out.body_to_base_x_m = {bx, std::sqrt(cov(0, 0))};
    out.body_to_base_y_m = {by, std::sqrt(cov(1, 1))};
    if (pass == 0 && !spins.empty()) {
      const size_t k = spins.front();
      for (size_t i = 0; i < s.mocap_t.size(); ++i) {
        if (s.mocap_t[i] >= snaps[k].t_s && s.mocap_t[i] <= snaps[k + 1].t_s) {
          out.trace.spin_x_m.push_back(s.mx[i]);
          out.trace.spin_y_m.push_back(s.my[i]);
        }
      }
      out.trace.spin_centre_x_m = sol(2);
      out.trace.spin_centre_y_m = sol(3);
      out.trace.spin_radius_m = std::hypot(bx, by);
    }

    // base_link at each snapshot.
    auto base = [&](const Snapshot& sn) {
      const mocap::Pose2 p = mocap::compose({sn.x, sn.y, sn.yaw}, {bx, by, 0.0});
      return std::array<double, 2>{p.x_m, p.y_m};
    };
    // Heading offset from the straight runs' chords.
    double ss = 0.0;
    double sc = 0.0;
    std::vector<double> offsets;
    for (size_t k = 0; k < moves.size(); ++k) {
      if (moves[k]->kind != PhaseKind::kStraight) {
        continue;
      }
      const auto b0 = base(snaps[k]);
      const auto b1 = base(snaps[k + 1]);
      const double dir = std::atan2(b1[1] - b0[1], b1[0] - b0[0]);
      const double heading = moves[k]->sign > 0.0 ? dir : dir + kPi;
      const double off = wrap(heading - 0.5 * (snaps[k].yaw + snaps[k + 1].yaw));
      offsets.push_back(off);
      ss += std::sin(off);
      sc += std::cos(off);
    }
    if (offsets.size() < 2) {
      throw CalibrationError("the excitation needs at least two straight runs");
    }
    btheta = std::atan2(ss, sc);
    double var = 0.0;
    for (const double o : offsets) {
      var += wrap(o - btheta) * wrap(o - btheta);
    }
    out.body_to_base_yaw_rad = {btheta, std::sqrt(var / static_cast<double>(offsets.size() - 1) /
                                                  static_cast<double>(offsets.size()))};

    // Wheels: yaw changes give u = s_l / b and w = s_r / b, straight distances give b.
    Eigen::MatrixXd Y(static_cast<Eigen::Index>(moves.size()), 2);
    Eigen::VectorXd dpsi(static_cast<Eigen::Index>(moves.size()));
    for (size_t k = 0; k < moves.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      Y(i, 0) = -(snaps[k + 1].left_m - snaps[k].left_m);
      Y(i, 1) = snaps[k + 1].right_m - snaps[k].right_m;
      dpsi(i) = snaps[k + 1].yaw - snaps[k].yaw;
    }
    const Eigen::Matrix2d YtY = Y.transpose() * Y;
    const Eigen::Vector2d uw = YtY.ldlt().solve(Y.transpose() * dpsi);
    const double sy2 = (dpsi - Y * uw).squaredNorm() / std::max<double>(1.0, static_cast<double>(moves.size()) - 2.0);
    const Eigen::Matrix2d cov_uw = sy2 * YtY.inverse();
    double sdq = 0.0;
    double sqq = 0.0;
    std::vector<std::array<double, 2>> dq;
    for (size_t k = 0; k < moves.size(); ++k) {
      if (moves[k]->kind != PhaseKind::kStraight) {
        continue;
      }
      const auto b0 = base(snaps[k]);
      const auto b1 = base(snaps[k + 1]);
      const double dl = snaps[k + 1].left_m - snaps[k].left_m;
      const double dr = snaps[k + 1].right_m - snaps[k].right_m;
      const double d = std::copysign(std::hypot(b1[0] - b0[0], b1[1] - b0[1]), dl + dr);
      const double q = 0.5 * (uw(0) * dl + uw(1) * dr);
      dq.push_back({d, q});
      sdq += d * q;
      sqq += q * q;
    }
    b = sdq / sqq;
    double sd2 = 0.0;
    for (const auto& [d, q] : dq) {
      sd2 += (d - b * q) * (d - b * q);
    }
    sd2 /= std::max<double>(1.0, static_cast<double>(dq.size()) - 1.0);
    const double sigma_b = std::sqrt(sd2 / sqq);
    sl = uw(0) * b;
    sr = uw(1) * b;
    out.wheel_base_m = {b, sigma_b};
    out.left_wheel_scale = {sl, std::hypot(b * std::sqrt(cov_uw(0, 0)), uw(0) * sigma_b)};
    out.right_wheel_scale = {sr, std::hypot(b * std::sqrt(cov_uw(1, 1)), uw(1) * sigma_b)};
  }

  // Gyro: its heading change over the body's in the spins (bias removed), through the origin.
  {
    double sgm = 0.0;
    double smm = 0.0;
    std::vector<std::array<double, 2>> gm;
    for (size_t k = 0; k < moves.size(); ++k) {
      if (moves[k]->kind != PhaseKind::kSpin) {
        continue;
      }
      const double dg = snaps[k + 1].gyro - snaps[k].gyro -
                        out.gyro_bias_rad_s.value * (snaps[k + 1].t_s - snaps[k].t_s);
      const double dm = snaps[k + 1].yaw - snaps[k].yaw;
      gm.push_back({dg, dm});
      sgm += dg * dm;
      smm += dm * dm;
    }
    const double ratio = sgm / smm;
    double s2 = 0.0;
    for (const auto& [g, m] : gm) {
      s2 += (g - ratio * m) * (g - ratio * m);
    }
    s2 /= std::max<double>(1.0, static_cast<double>(gm.size()) - 1.0);
    out.gyro_scale = {nominal.gyro_scale * ratio, nominal.gyro_scale * std::sqrt(s2 / smm)};

    // Mocap latency: the body's yaw at stamp t is the gyro's (in true radians) at t - delta.
    std::vector<double> g_true(s.gyro.size());
    for (size_t i = 0; i < s.gyro.size(); ++i) {
      g_true[i] = (s.gyro[i] - out.gyro_bias_rad_s.value * s.odom_t[i]) / ratio;
    }
    auto cost = [&](double delta) {
      double j = 0.0;
      for (size_t k = 0; k < moves.size(); ++k) {
        if (moves[k]->kind != PhaseKind::kSpin) {
          continue;
        }
        double sum = 0.0;
        double sum2 = 0.0;
        double n = 0.0;
        for (size_t i = 0; i < s.mocap_t.size(); ++i) {
          if (s.mocap_t[i] < moves[k]->start_s || s.mocap_t[i] > snaps[k + 1].t_s) {
            continue;
          }
          const double e = s.myaw[i] - interp(s.odom_t, g_true, s.mocap_t[i] - delta);
          sum += e;
          sum2 += e * e;
          n += 1.0;
        }
        if (n > 0.0) {
          j += sum2 - sum * sum / n;
        }
      }
      return j;
    };
    const double h = 0.0005;
    const std::vector<double> shifts = range(-0.05, 0.15, h);
    std::vector<double> c;
    for (const double d : shifts) {
      c.push_back(cost(d));
    }
    const auto it = std::min_element(c.begin(), c.end());
    const auto i = static_cast<size_t>(it - c.begin());
    if (i == 0 || i + 1 == c.size()) {
      throw CalibrationError("the mocap latency estimate is at its search bound (" +
                             num(shifts[i]) + " s of -0.05..0.15 s): are the mocap and robot "
                             "clocks the same?");
    }
    const Vertex v = parabola(shifts[i], h, c[i - 1], c[i], c[i + 1]);
    double n = 0.0;
    for (size_t k = 0; k < moves.size(); ++k) {
      if (moves[k]->kind == PhaseKind::kSpin) {
        for (const double t : s.mocap_t) {
          n += t >= moves[k]->start_s && t <= snaps[k + 1].t_s ? 1.0 : 0.0;
        }
      }
    }
    const double s2m = c[i] / std::max(1.0, n - 5.0);
    out.mocap_latency_s = {v.x,
                           v.curvature > 0.0 ? std::sqrt(2.0 * s2m / v.curvature) : 0.0};
    out.trace.mocap_shift_grid_s = shifts;
    out.trace.mocap_shift_cost = c;
  }
  for (const auto& [name, e] : estimates(out)) {
    if (!std::isfinite(e->value) || !std::isfinite(e->sigma)) {
      throw CalibrationError("the " + std::string(name) + " estimate is not a number: the "
                             "recording does not determine it (did the robot drive the whole "
                             "excitation?)");
    }
  }
  return out;
}

std::string result_json(const CalibrationResult& result, const Recording& recording,
                        const Excitation& excitation) {
  nlohmann::json j;
  for (const auto& [name, e] : estimates(result)) {
    j[name] = {{"value", e->value}, {"sigma", e->sigma}};
  }
  j["wheel_rms_m_s"] = result.wheel_rms_m_s;
  j["driving_s"] = excitation.driving_s();
  j["odometry_samples"] = recording.odometry.size();
  j["mocap_samples"] = recording.mocap.size();
  return j.dump(2) + "\n";
}

}  // namespace airpath::calibration
