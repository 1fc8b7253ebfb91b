// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_calibration/sim_recording.hpp"

#include <cmath>
#include <random>
#include <vector>

#include "airpath_kobuki/odometry_core.hpp"
#include "airpath_mocap/frames_core.hpp"

namespace airpath::calibration {
namespace {
constexpr int64_t kMs = 1'000'000;
int64_t ms(double s) { return std::llround(s * 1e3); }
}  // namespace

Recording record_excitation(const SimWorld& world, const Excitation& excitation) {
  kobuki::SimKobukiCore robot(world.robot, 0);
  kobuki::DriverCore driver(world.driver);
  std::mt19937 rng(world.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<uint8_t> tx = driver.connect(0);
  robot.receive(tx, 0);

  Recording rec;
  rec.start_ns = ms(world.warmup_s) * kMs;
  const int64_t end_ns = rec.start_ns + ms(excitation.duration_s() + 0.5) * kMs;
  const int64_t command_ms = std::max<int64_t>(1, ms(world.command_period_s));
  const int64_t phase_ms = ms(world.feedback_phase_s);
  uint64_t mocap_count = 0;
  int64_t next_mocap_ns = 0;
  for (int64_t now = kMs; now <= end_ns; now += kMs) {
    const int64_t now_ms = now / kMs;
    if (now >= rec.start_ns && now_ms % command_ms == 0) {
      const Twist c = excitation.command(static_cast<double>(now - rec.start_ns) * 1e-9);
      tx.clear();
      driver.command({c.v_m_s, c.w_rad_s}, now, tx);
      if (!tx.empty()) {
        robot.receive(tx, now);
      }
      rec.commands.push_back({now, c.v_m_s, c.w_rad_s});
    }
    if ((now_ms - phase_ms) % 20 == 0) {
      const std::vector<uint8_t> packet = robot.step(now);
      tx.clear();
      driver.receive(packet, now, tx, [](const kobuki::Feedback&) {});
      if (!tx.empty()) {
        robot.receive(tx, now);
      }
      if (const auto& b = driver.basic(); b && driver.odometry().updates > 0) {
        const auto& o = driver.odometry();
        rec.odometry.push_back({now, b->left_encoder, b->right_encoder, o.gyro_heading_rad,
                                o.gyro_rate_rad_s});
      }
    }
    if (now >= next_mocap_ns) {
      robot.advance(now);
      const kobuki::SimTruth& t = robot.truth();
      // The rigid body: base_link = body (+) body_to_base, so body = base_link (+) its inverse.
      const mocap::Pose2 body = mocap::compose(
        {t.x_m, t.y_m, t.yaw_rad},
        mocap::inverse({world.body_to_base_x_m, world.body_to_base_y_m, world.body_to_base_yaw_rad}));
      MocapSample m;
      m.t_ns = now + std::llround(world.mocap_stamp_late_s * 1e9);
      m.x_m = body.x_m + world.mocap_noise_m * normal(rng);
      m.y_m = body.y_m + world.mocap_noise_m * normal(rng);
      m.yaw_rad = kobuki::wrap_angle(body.yaw_rad + world.mocap_heading_noise_rad * normal(rng));
      rec.mocap.push_back(m);
      ++mocap_count;
      next_mocap_ns = std::llround(static_cast<double>(mocap_count) * 1e9 / world.mocap_rate_hz);
    }
  }
  return rec;
}

}  // namespace airpath::calibration
