// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_calibration/calibrator.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "airpath_calibration/calibration_plot.hpp"
#include "airpath_core/endpoint.hpp"
#include "airpath_kobuki/protocol_core.hpp"
#include "airpath_mocap/frames_core.hpp"
#include "airpath_msgs/msg/MocapRigidBody.hpp"
#include "airpath_msgs/msg/Odometry.hpp"
#include "airpath_msgs/msg/RobotState.hpp"
#include "airpath_msgs/msg/VelocityCommand.hpp"

namespace airpath::calibration {
namespace {

/// The Kobuki's radius (kobuki.md §4: 351.5 mm diameter), for the room check.
constexpr double kRobotRadiusM = 0.176;
/// The wheels must have turned this long after the first motion command (longer than any dead
/// time the estimator accepts, 0.6 s, plus the ramp).
constexpr double kMustMoveS = 1.0;

nlohmann::json to_json(const Estimate& e) { return {{"value", e.value}, {"sigma", e.sigma}}; }

}  // namespace

void Calibrator::Config::validate() const {
  AIRPATH_CONFIG_CHECK(!result_file.empty(), "result_file must name the JSON file to write");
  AIRPATH_CONFIG_CHECK(rigid_body_id >= 0, "rigid_body_id must be >= 0");
  AIRPATH_CONFIG_CHECK(std::isfinite(room_m) && room_m > 0.0 && room_m <= 100.0,
                       "room_m must be a side in 0..100 m");
  AIRPATH_CONFIG_CHECK(std::isfinite(wait_s) && wait_s >= 0.5 && wait_s <= 600.0,
                       "wait_s must be 0.5..600 s");
  AIRPATH_CONFIG_CHECK(std::isfinite(stale_s) && stale_s >= 0.05 && stale_s <= 5.0,
                       "stale_s must be 0.05..5 s");
  AIRPATH_CONFIG_CHECK(std::isfinite(driver_gyro_scale) && driver_gyro_scale >= 0.5 &&
                         driver_gyro_scale <= 1.5,
                       "driver_gyro_scale must be 0.5..1.5 (the driver's gyro_scale)");
  AIRPATH_CONFIG_CHECK(std::isfinite(fusion_mocap_latency_s) &&
                         std::abs(fusion_mocap_latency_s) <= 0.5,
                       "fusion_mocap_latency_s must be -0.5..0.5 s");
}

struct Calibrator::Impl {
  enum class Stage { kWaiting, kDriving, kDone };

  core::Context* ctx = nullptr;
  Config config;
  Excitation excitation{Excitation::Config{}};
  Recording rec;
  Stage stage = Stage::kWaiting;
  int64_t activated_ns = 0;
  int64_t last_odometry_ns = -1;
  int64_t last_mocap_ns = -1;   ///< clock time of the last tracked pose's arrival
  double start_x = 0.0, start_y = 0.0;
  std::string safety;           ///< a safety input that fired, empty if none
  std::unique_ptr<core::Reader<msg::Odometry>> odometry_reader;
  std::unique_ptr<core::Reader<msg::MocapRigidBody>> mocap_reader;
  std::unique_ptr<core::Reader<msg::RobotState>> state_reader;
  std::unique_ptr<core::Writer<msg::VelocityCommand>> cmd_writer;
  std::unique_ptr<core::Timer> tick;

  void write_command(double v, double w) {
    msg::VelocityCommand m{};
    m.header.stamp_ns = ctx->clock().now_ns();
    m.header.frame_id = const_cast<char*>("base_link");
    m.robot_id = config.robot_id;
    m.v_m_s = v;
    m.w_rad_s = w;
    cmd_writer->write(m);
    if (stage == Stage::kDriving) {
      rec.commands.push_back({m.header.stamp_ns, v, w});
    }
  }

  /// Stops the robot and the process with one error line.
  void fail(const std::string& why) {
    stage = Stage::kDone;
    write_command(0.0, 0.0);
    tick.reset();
    ctx->log().error("calibration failed: {}; robot stopped, nothing written", why);
    ctx->request_shutdown(1);
  }

  void on_tick() {
    const int64_t now = ctx->clock().now_ns();
    const double age_odom = last_odometry_ns < 0 ? INFINITY : (now - last_odometry_ns) * 1e-9;
    const double age_mocap = last_mocap_ns < 0 ? INFINITY : (now - last_mocap_ns) * 1e-9;
    if (stage == Stage::kWaiting) {
      write_command(0.0, 0.0);
      if (age_odom < config.stale_s && age_mocap < config.stale_s && safety.empty()) {
        stage = Stage::kDriving;
        rec.start_ns = now;
        const MocapSample& m = rec.mocap.back();
        start_x = m.x_m;
        start_y = m.y_m;
        ctx->log().info("driving the excitation: {:.0f} s ({:.0f} s of motion) within {} m of "
                        "the start", excitation.duration_s(), excitation.driving_s(),
                        excitation.reach_m());
        return;
      }
      if ((now - activated_ns) * 1e-9 > config.wait_s) {
        fail(age_odom >= config.stale_s
               ? "no odometry on '" + odometry_reader->topic_name() + "' for robot_id " +
                   std::to_string(config.robot_id) + " within " + std::to_string(config.wait_s) +
                   " s: is the Kobuki driver running and connected?"
             : age_mocap >= config.stale_s
               ? "no tracked pose of rigid body " + std::to_string(config.rigid_body_id) +
                   " on '" + mocap_reader->topic_name() + "' within " +
                   std::to_string(config.wait_s) +
                   " s: is Motive streaming it, and is rigid_body_id right?"
               : "the robot's safety input is set (" + safety + ")");
      }
      return;
    }
    if (stage != Stage::kDriving) {
      return;
    }
    const double t = (now - rec.start_ns) * 1e-9;
    if (!safety.empty()) {
      return fail(safety);
    }
    if (age_odom > config.stale_s) {
      return fail("odometry lost for " + std::to_string(age_odom) + " s while driving");
    }
    if (age_mocap > config.stale_s) {
      return fail("rigid body " + std::to_string(config.rigid_body_id) + " not tracked for " +
                  std::to_string(age_mocap) + " s while driving");
    }
    const MocapSample& m = rec.mocap.back();
    const double away = std::max(std::abs(m.x_m - start_x), std::abs(m.y_m - start_y));
    if (away + kRobotRadiusM > 0.5 * config.room_m + 0.05) {
      return fail("the robot left the free square of room_m " + std::to_string(config.room_m) +
                  " m around its start (" + std::to_string(away) + " m away)");
    }
    if (t > excitation.config().first_rest_s + kMustMoveS && moved_ticks() == 0) {
      return fail("the wheels did not turn " + std::to_string(kMustMoveS) +
                  " s after the first motion command: are they held, or the motors off?");
    }
    if (t <= excitation.duration_s() + 0.2) {
      const Twist u = excitation.command(t);
      write_command(u.v_m_s, u.w_rad_s);
      return;
    }
    finish();
  }

  int64_t moved_ticks() const {
    int64_t n = 0;
    for (size_t i = 1; i < rec.odometry.size(); ++i) {
      n += std::abs(static_cast<int16_t>(
             static_cast<uint16_t>(rec.odometry[i].left_ticks - rec.odometry[i - 1].left_ticks))) +
           std::abs(static_cast<int16_t>(static_cast<uint16_t>(
             rec.odometry[i].right_ticks - rec.odometry[i - 1].right_ticks)));
    }
    return n;
  }

  void finish() {
    write_command(0.0, 0.0);
    stage = Stage::kDone;
    tick.reset();
    Nominal nominal;
    nominal.tick_to_m = kobuki::kTickToM;
    nominal.gyro_scale = config.driver_gyro_scale;
    nominal.mocap_latency_s = config.fusion_mocap_latency_s;
    try {
      const CalibrationResult r = estimate(rec, excitation, nominal);
      nlohmann::json j = {
        {"latency_s", to_json(r.latency_s)},
        {"wheel_lag_s", to_json(r.wheel_lag_s)},
        {"left_wheel_scale", to_json(r.left_wheel_scale)},
        {"right_wheel_scale", to_json(r.right_wheel_scale)},
        {"wheel_base_m", to_json(r.wheel_base_m)},
        {"gyro_scale", to_json(r.gyro_scale)},
        {"gyro_bias_rad_s", to_json(r.gyro_bias_rad_s)},
        {"body_to_base_x_m", to_json(r.body_to_base_x_m)},
        {"body_to_base_y_m", to_json(r.body_to_base_y_m)},
        {"body_to_base_yaw_rad", to_json(r.body_to_base_yaw_rad)},
        {"mocap_latency_s", to_json(r.mocap_latency_s)},
        {"wheel_rms_m_s", r.wheel_rms_m_s},
        {"driving_s", excitation.driving_s()},
        {"odometry_samples", rec.odometry.size()},
        {"mocap_samples", rec.mocap.size()},
      };
      const std::filesystem::path file(config.result_file);
      write_calibration_plot((file.parent_path() / "calibration.png").string(), r);
      const std::string tmp = config.result_file + ".tmp";
      {
        std::ofstream out(tmp);
        out << j.dump(2) << '\n';
        if (!out) {
          throw std::runtime_error("cannot write " + tmp);
        }
      }
      std::error_code ec;
      std::filesystem::rename(tmp, file, ec);
      if (ec) {
        throw std::runtime_error("cannot write " + config.result_file + ": " + ec.message());
      }
    } catch (const std::exception& e) {
      ctx->log().error("calibration failed: {}; robot stopped, nothing written", e.what());
      ctx->request_shutdown(1);
      return;
    }
    ctx->log().info("calibration done: {} odometry samples, {} poses", rec.odometry.size(),
                    rec.mocap.size());
    ctx->request_shutdown(0);
  }
};

void Calibrator::configure(core::Context& ctx) {
  auto impl = std::make_shared<Impl>();
  impl->ctx = &ctx;
  impl->config = ctx.params<Config>();
  // The excitation must fit the room with the robot's footprint, before anything moves.
  const double needed = 2.0 * (impl->excitation.reach_m() + kRobotRadiusM);
  if (needed > impl->config.room_m) {
    throw core::ConfigError("room_m " + std::to_string(impl->config.room_m) +
                            " m is too small: the excitation needs a free square of " +
                            std::to_string(needed) + " m around the robot's start");
  }
  Impl* p = impl.get();
  impl->odometry_reader = ctx.create_reader<msg::Odometry>(
    "robot/odometry", "sensor", [p](const msg::Odometry& o, const dds_sample_info_t&) {
      if (o.robot_id != p->config.robot_id) {
        return;
      }
      p->last_odometry_ns = p->ctx->clock().now_ns();
      if (p->stage == Impl::Stage::kDriving) {
        p->rec.odometry.push_back({o.header.stamp_ns, o.left_encoder_ticks, o.right_encoder_ticks,
                                   o.gyro_heading_rad, o.gyro_rate_rad_s});
      }
    });
  impl->mocap_reader = ctx.create_reader<msg::MocapRigidBody>(
    "mocap/rigid_body", "sensor", [p](const msg::MocapRigidBody& b, const dds_sample_info_t&) {
      if (b.id != p->config.rigid_body_id || !b.tracking_valid) {
        return;
      }
      p->last_mocap_ns = p->ctx->clock().now_ns();
      const mocap::Quat q{b.orientation_xyzw[0], b.orientation_xyzw[1], b.orientation_xyzw[2],
                          b.orientation_xyzw[3]};
      const MocapSample m{b.header.stamp_ns, b.position_m[0], b.position_m[1], mocap::yaw_of(q)};
      if (p->stage == Impl::Stage::kDriving) {
        p->rec.mocap.push_back(m);
      } else {
        p->rec.mocap.assign(1, m);  // the newest, for the start position
      }
    });
  impl->state_reader = ctx.create_reader<msg::RobotState>(
    "robot/state", "state", [p](const msg::RobotState& s, const dds_sample_info_t&) {
      if (s.robot_id != p->config.robot_id) {
        return;
      }
      p->safety = s.bumper != 0 ? "bumper pressed"
                  : s.cliff != 0 ? "cliff sensor"
                  : s.wheel_drop != 0 ? "wheel dropped (robot lifted?)"
                                      : "";
    });
  impl->cmd_writer = ctx.create_writer<msg::VelocityCommand>("control/cmd_vel", "command");
  impl_ = std::move(impl);
}

void Calibrator::activate() {
  impl_->activated_ns = impl_->ctx->clock().now_ns();
  Impl* p = impl_.get();
  impl_->tick = impl_->ctx->create_timer(0.02, [p] { p->on_tick(); });
}

void Calibrator::deactivate() {
  impl_->tick.reset();
  impl_->write_command(0.0, 0.0);
}

void Calibrator::cleanup() { impl_.reset(); }

}  // namespace airpath::calibration

AIRPATH_REGISTER_COMPONENT(airpath::calibration::Calibrator, "airpath_calibration::Calibrator")
