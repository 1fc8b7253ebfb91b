// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "airpath_mocap/client_core.hpp"
#include "airpath_mocap/pose_fusion_core.hpp"
#include "airpath_mocap/sim_motive_core.hpp"
#include "mocap_test_util.hpp"

namespace mocap = airpath::mocap;
namespace natnet = airpath::mocap::natnet;
using mocap::MocapVerdict;
using mocap::Pose2;
using mocap::PoseEstimate;
using mocap::PoseSourceKind;

namespace {

constexpr int64_t kMs = 1'000'000;
constexpr double kPi = std::numbers::pi;

double sec(int64_t ns) {
  return 1e-9 * static_cast<double>(ns);
}

// The whole mocap path without sockets: simulated Motive -> NatNet bytes -> client session,
// plus Kobuki-like odometry with a 1 % scale error and a gyro bias, all from one circle.
class World {
 public:
  World(double rate_hz, mocap::SimMotiveSettings s = {}) : rate_hz_(rate_hz) {
    s.rate_hz = rate_hz;
    s.version = {4, 1, 0, 0};
    sim_.emplace(s, 0);
    server_.emplace(*sim_, 5.0);
    std::vector<std::vector<uint8_t>> out;
    client_.on_timer(0, out);
    exchange(out);
  }

  airpath::mocap::test::Circle circle;
  double odom_scale = 1.01;
  double gyro_bias_rad_s = 0.004;

  Pose2 truth(int64_t t) const { return circle.at(sec(t)); }

  /// Advances the world to 't': ground truth and odometry at 50 Hz, mocap frames at the rate.
  /// Returns the mocap bodies and odometry samples that came out, in time order.
  struct Event {
    bool is_odometry;
    mocap::OdometrySample odometry;
    mocap::RigidBodyPose body;
  };
  std::vector<Event> run_until(int64_t t_end) {
    std::vector<Event> events;
    while (true) {
      const int64_t t_odom = odom_k_ * 20 * kMs;
      const int64_t t_frame = sim_->due_ns(frame_k_);
      if (std::min(t_odom, t_frame) > t_end) {
        break;
      }
      if (t_odom <= t_frame) {
        sim_->add_ground_truth(t_odom, truth(t_odom), circle.speed_m_s, circle.w_rad_s());
        events.push_back({true, odometry(t_odom), {}});
        ++odom_k_;
      } else {
        natnet::FrameOfData f;
        if (sim_->make_frame(frame_k_, t_frame, f)) {
          std::vector<uint8_t> bytes;
          natnet::encode_frame(f, {4, 1, 0, 0}, bytes);
          std::vector<mocap::RigidBodyPose> bodies;
          std::vector<std::vector<uint8_t>> out;
          EXPECT_FALSE(client_.handle(bytes, t_frame, bodies, out));
          for (const auto& b : bodies) {
            events.push_back({false, {}, b});
          }
        }
        ++frame_k_;
      }
    }
    return events;
  }

  const mocap::MotiveSimulator& sim() const { return *sim_; }

 private:
  void exchange(std::vector<std::vector<uint8_t>>& out) {
    std::vector<mocap::MotiveServerSession::Reply> replies;
    for (const auto& d : out) {
      server_->handle(d, {0x7F000001, 5000}, 0, replies);
    }
    out.clear();
    std::vector<mocap::RigidBodyPose> bodies;
    for (const auto& r : replies) {
      client_.handle(r.bytes, 0, bodies, out);
    }
  }

  mocap::OdometrySample odometry(int64_t t) {
    // Integrate the true body-frame increments with a scale error and a gyro bias, from an
    // odom origin at the start pose.
    const Pose2 now = truth(t);
    if (have_last_) {
      const Pose2 d = mocap::between(last_truth_, now);
      odom_ = mocap::compose(
          odom_, Pose2{odom_scale * d.x_m, odom_scale * d.y_m, d.yaw_rad + gyro_bias_rad_s * 0.02});
    }
    have_last_ = true;
    last_truth_ = now;
    return {t, odom_, circle.speed_m_s * odom_scale, circle.w_rad_s() + gyro_bias_rad_s};
  }

  double rate_hz_;
  std::optional<mocap::MotiveSimulator> sim_;
  std::optional<mocap::MotiveServerSession> server_;
  mocap::ClientSession client_{mocap::ClientSessionConfig{}};
  uint64_t frame_k_ = 0;
  uint64_t odom_k_ = 0;
  bool have_last_ = false;
  Pose2 last_truth_;
  Pose2 odom_;
};

struct Errors {
  double max_position_m = 0.0;
  double max_heading_rad = 0.0;
  size_t outputs = 0;
  void add(const PoseEstimate& e, const Pose2& truth) {
    max_position_m =
        std::max(max_position_m, std::hypot(e.pose.x_m - truth.x_m, e.pose.y_m - truth.y_m));
    max_heading_rad =
        std::max(max_heading_rad, std::abs(mocap::wrap_angle(e.pose.yaw_rad - truth.yaw_rad)));
    ++outputs;
  }
};

mocap::Vec3 vec(const mocap::RigidBodyPose& b) {
  return b.position_m;
}

}  // namespace

// With 1 % of the frames flipped by 180 deg, no flip reaches the fused pose.
TEST(PoseFilter, rejects_every_injected_180_deg_flip) {
  mocap::SimMotiveSettings s;
  s.flip_probability = 0.01;
  s.tracking_loss_rate_hz = 0.0;
  World world(120.0, s);
  mocap::PoseFilter filter({});
  Errors err;
  for (const auto& e : world.run_until(30'000 * kMs)) {
    if (e.is_odometry) {
      filter.add_odometry(e.odometry);
      continue;
    }
    PoseEstimate out;
    if (filter.add_mocap(e.body.exposure_ns, vec(e.body), e.body.orientation_xyzw, out) ==
        MocapVerdict::kAccepted) {
      err.add(out, world.truth(out.stamp_ns));
      EXPECT_EQ(out.source, PoseSourceKind::kFused);
    }
  }
  const uint64_t flips = world.sim().counters().flipped_frames;
  std::printf("flips injected %llu, rejected %llu, outputs %zu, max error %.2f mm %.4f rad\n",
              static_cast<unsigned long long>(flips),
              static_cast<unsigned long long>(filter.counters().rejected_heading), err.outputs,
              1e3 * err.max_position_m, err.max_heading_rad);
  EXPECT_GT(flips, 20u);  // 3600 frames x 1 %
  // Every flipped frame rejected (at most the first few may fall before initialisation).
  EXPECT_GE(filter.counters().rejected_heading + 3, flips);
  EXPECT_LE(filter.counters().rejected_heading, flips);
  EXPECT_GT(err.outputs, 3400u);
  EXPECT_LT(err.max_heading_rad, 0.02) << "a flip reached the output";
  EXPECT_LT(err.max_position_m, 0.003);
}

// Through a 0.5 s mocap dropout odometry carries the pose within 10 mm of the truth.
TEST(PoseFilter, bridges_a_half_second_dropout_within_10_mm) {
  mocap::SimMotiveSettings s;
  s.dropout_s = 0.5;
  s.dropout_start_s = 5.0;
  s.tracking_loss_rate_hz = 0.0;
  World world(120.0, s);
  mocap::PoseFilter filter({});
  Errors during;
  Errors after;
  double var_before = 0.0;
  double var_end = 0.0;
  for (const auto& e : world.run_until(8'000 * kMs)) {
    if (e.is_odometry) {
      if (const auto out = filter.add_odometry(e.odometry)) {
        EXPECT_EQ(out->source, PoseSourceKind::kOdometry);
        during.add(*out, world.truth(out->stamp_ns));
        var_end = out->covariance[0];
      }
      continue;
    }
    PoseEstimate out;
    if (filter.add_mocap(e.body.exposure_ns, vec(e.body), e.body.orientation_xyzw, out) ==
        MocapVerdict::kAccepted) {
      if (out.stamp_ns < 5'000 * kMs) {
        var_before = out.covariance[0];
      }
      if (out.stamp_ns > 5'600 * kMs) {
        after.add(out, world.truth(out.stamp_ns));
      }
    }
  }
  std::printf("dropout: %zu odometry outputs, max error %.2f mm %.4f rad; after: %.2f mm\n",
              during.outputs, 1e3 * during.max_position_m, during.max_heading_rad,
              1e3 * after.max_position_m);
  // 0.5 s at 50 Hz, minus the first 50 ms while mocap still counts as fresh.
  EXPECT_GE(during.outputs, 20u);
  EXPECT_LT(during.max_position_m, 0.010);
  EXPECT_LT(during.max_heading_rad, 0.01);
  EXPECT_GT(var_end, 4.0 * var_before);  // the covariance says the pose got worse
  EXPECT_GT(after.outputs, 200u);
  EXPECT_LT(after.max_position_m, 0.003);
}

TEST(PoseFilter, stops_dead_reckoning_after_its_limit) {
  mocap::SimMotiveSettings s;
  s.dropout_s = 3.0;
  s.dropout_start_s = 2.0;
  s.tracking_loss_rate_hz = 0.0;
  World world(120.0, s);
  mocap::PoseFilterConfig c;
  c.max_dead_reckoning_s = 1.0;
  mocap::PoseFilter filter(c);
  int64_t last_output = 0;
  int64_t first_after = 0;
  for (const auto& e : world.run_until(7'000 * kMs)) {
    if (e.is_odometry) {
      if (const auto out = filter.add_odometry(e.odometry)) {
        last_output = out->stamp_ns;
      }
      continue;
    }
    PoseEstimate out;
    if (filter.add_mocap(e.body.exposure_ns, vec(e.body), e.body.orientation_xyzw, out) ==
            MocapVerdict::kAccepted &&
        out.stamp_ns > 5'000 * kMs && first_after == 0) {
      first_after = out.stamp_ns;
    }
  }
  // Mocap is gone from 2 s to 5 s: odometry outputs end about 1 s after the last mocap.
  EXPECT_NEAR(sec(last_output), 3.0, 0.05);
  // 3 s without mocap: the filter proves init_samples consistent samples again first.
  EXPECT_GT(first_after, 5'000 * kMs);
  EXPECT_LT(first_after, 5'100 * kMs);
  EXPECT_EQ(filter.counters().initialisations, 2u);
}

TEST(PoseFilter, a_flipped_first_sample_does_not_initialise_the_filter) {
  mocap::PoseFilter filter({});
  const mocap::Quat good = mocap::quat_from_yaw(0.5);
  const mocap::Quat flipped = mocap::quat_from_yaw(0.5 + kPi);
  PoseEstimate out;
  for (int64_t k = 0; k < 20; ++k) {
    filter.add_odometry({k * 20 * kMs, {}, 0.0, 0.0});
  }
  // flipped, good, good, good: the flipped one is discarded when the next disagrees with it.
  EXPECT_EQ(filter.add_mocap(10 * kMs, {1, 1, 0}, flipped, out), MocapVerdict::kInitialising);
  EXPECT_EQ(filter.add_mocap(20 * kMs, {1, 1, 0}, good, out), MocapVerdict::kInitialising);
  EXPECT_EQ(filter.add_mocap(30 * kMs, {1, 1, 0}, good, out), MocapVerdict::kInitialising);
  EXPECT_EQ(filter.add_mocap(40 * kMs, {1, 1, 0}, good, out), MocapVerdict::kAccepted);
  EXPECT_NEAR(out.pose.yaw_rad, 0.5, 1e-9);
  EXPECT_EQ(filter.add_mocap(50 * kMs, {1, 1, 0}, flipped, out), MocapVerdict::kRejectedHeading);
  // The same flip with the other quaternion sign is the same heading: also rejected.
  const mocap::Quat neg{-flipped[0], -flipped[1], -flipped[2], -flipped[3]};
  EXPECT_EQ(filter.add_mocap(60 * kMs, {1, 1, 0}, neg, out), MocapVerdict::kRejectedHeading);
  EXPECT_EQ(filter.add_mocap(70 * kMs, {1.3, 1, 0}, good, out), MocapVerdict::kRejectedPosition);
  EXPECT_EQ(filter.add_mocap(80 * kMs, {1, 1, 0}, good, out), MocapVerdict::kAccepted);
}

TEST(PoseFilter, heading_change_that_the_gyro_also_saw_is_accepted) {
  // A real 90 deg turn in 0.5 s: odometry turns with it, so mocap is consistent.
  mocap::PoseFilter filter({});
  PoseEstimate out;
  const double w = kPi / 2 / 0.5;
  int accepted = 0;
  for (int64_t ms = 0; ms <= 600; ms += 2) {
    const double yaw = std::min(ms, int64_t{500}) * 1e-3 * w;
    if (ms % 20 == 0) {
      filter.add_odometry({ms * kMs, {0, 0, yaw}, 0.0, ms < 500 ? w : 0.0});
    }
    if (ms % 8 == 0 && ms > 0) {
      accepted += filter.add_mocap(ms * kMs, {0, 0, 0}, mocap::quat_from_yaw(yaw), out) ==
                  MocapVerdict::kAccepted;
    }
  }
  EXPECT_GT(accepted, 60);
  EXPECT_EQ(filter.counters().rejected_heading, 0u);
  EXPECT_NEAR(out.pose.yaw_rad, kPi / 2, 1e-3);
}

TEST(PoseFilter, mocap_only_passes_through_and_still_rejects_flips) {
  mocap::PoseFilter filter({});
  PoseEstimate out;
  int flips_rejected = 0;
  for (int k = 1; k <= 360; ++k) {
    const double t = k / 120.0;
    const Pose2 p = airpath::mocap::test::Circle{}.at(t);
    const bool flip = k % 50 == 0;
    const MocapVerdict v =
        filter.add_mocap(static_cast<int64_t>(t * 1e9), {p.x_m, p.y_m, 0.1},
                         mocap::quat_from_yaw(p.yaw_rad + (flip ? kPi : 0.0)), out);
    if (flip) {
      flips_rejected += v == MocapVerdict::kRejectedHeading;
    } else if (v == MocapVerdict::kAccepted) {
      EXPECT_EQ(out.source, PoseSourceKind::kMocap);
      EXPECT_NEAR(out.pose.x_m, p.x_m, 1e-9);
      EXPECT_NEAR(out.pose.yaw_rad, p.yaw_rad, 1e-9);
    }
  }
  EXPECT_EQ(flips_rejected, 7);
  EXPECT_FALSE(filter.add_odometry({4'000 * kMs, {}, 0, 0}).has_value());
}

TEST(PoseFilter, applies_the_calibrated_body_to_base_offset) {
  mocap::PoseFilterConfig c;
  c.body_to_base = {-0.05, 0.0, kPi / 2};  // base_link 5 cm behind the body, turned 90 deg
  mocap::PoseFilter filter(c);
  // Body at (1, 2) facing +Y: base_link 5 cm behind along -Y, facing -X.
  const Pose2 base = filter.base_from_body({1.0, 2.0, 0.1}, mocap::quat_from_yaw(kPi / 2));
  EXPECT_NEAR(base.x_m, 1.0, 1e-12);
  EXPECT_NEAR(base.y_m, 1.95, 1e-12);
  EXPECT_NEAR(std::abs(base.yaw_rad), kPi, 1e-12);
}

TEST(PoseFilter, reinitialises_after_a_persistent_consistent_disagreement) {
  // The rigid body was redefined 90 deg off: after reinit_after_s the filter follows mocap.
  mocap::PoseFilter filter({});
  PoseEstimate out;
  int64_t followed_at = -1;
  for (int64_t ms = 0; ms <= 2000; ms += 10) {
    if (ms % 20 == 0) {
      filter.add_odometry({ms * kMs, {}, 0, 0});
    }
    const double yaw = ms < 500 ? 0.0 : kPi / 2;
    if (ms > 0 &&
        filter.add_mocap(ms * kMs, {0, 0, 0}, mocap::quat_from_yaw(yaw), out) ==
            MocapVerdict::kAccepted &&
        ms >= 500 && followed_at < 0) {
      followed_at = ms;
    }
  }
  EXPECT_GE(followed_at, 1000);  // 500 ms of rejections first
  EXPECT_LE(followed_at, 1100);
  EXPECT_NEAR(out.pose.yaw_rad, kPi / 2, 1e-9);
}

TEST(PoseFilter, a_late_mocap_sample_is_compared_with_odometry_of_its_own_time) {
  // 30 ms of latency at 0.3 m/s is 9 mm: without using the stamp the update would pull back.
  mocap::PoseFilter filter({});
  const airpath::mocap::test::Circle c;
  PoseEstimate out;
  double worst = 0.0;
  for (int64_t ms = 0; ms <= 3000; ms += 2) {
    const int64_t t = ms * kMs;
    if (ms % 20 == 0) {
      const Pose2 p = c.at(1e-3 * ms);
      filter.add_odometry({t, p, c.speed_m_s, c.w_rad_s()});  // odometry = truth, odom = map
    }
    if (ms % 8 == 0 && ms >= 40) {
      const int64_t exposure = t - 30 * kMs;
      const Pose2 p = c.at(1e-9 * static_cast<double>(exposure));
      if (filter.add_mocap(exposure, {p.x_m, p.y_m, 0}, mocap::quat_from_yaw(p.yaw_rad), out) ==
          MocapVerdict::kAccepted) {
        worst = std::max(worst, std::hypot(out.pose.x_m - p.x_m, out.pose.y_m - p.y_m));
      }
    }
  }
  EXPECT_LT(worst, 1e-4);
  const auto now = filter.estimate_at(3000 * kMs);
  ASSERT_TRUE(now.has_value());
  EXPECT_NEAR(now->pose.x_m, c.at(3.0).x_m, 1e-3);
}

TEST(PoseFilter, mocap_latency_s_shifts_the_stamps_to_the_exposure) {
  mocap::PoseFilterConfig c;
  c.mocap_latency_s = 0.030;
  c.init_samples = 1;
  mocap::PoseFilter filter(c);
  PoseEstimate out;
  ASSERT_EQ(filter.add_mocap(1000 * kMs, {1, 2, 0}, mocap::quat_from_yaw(0.5), out),
            MocapVerdict::kAccepted);
  EXPECT_EQ(out.stamp_ns, 970 * kMs);
  EXPECT_EQ(filter.last_mocap_ns(), 970 * kMs);
  // A sample stamped 20 ms later was exposed 20 ms later: newer, accepted, shifted alike.
  ASSERT_EQ(filter.add_mocap(1020 * kMs, {1, 2, 0}, mocap::quat_from_yaw(0.5), out),
            MocapVerdict::kAccepted);
  EXPECT_EQ(out.stamp_ns, 990 * kMs);
}

TEST(PoseFilter, mocap_latency_s_corrects_a_latency_the_stamps_do_not_show) {
  // Mocap stamped 30 ms after its exposure (arrival, say): compared with the odometry of the
  // stamp, the pose lags 9 mm at 0.3 m/s; with mocap_latency_s = 30 ms it is exact.
  const airpath::mocap::test::Circle c;
  const auto worst_error = [&](double mocap_latency_s) {
    mocap::PoseFilterConfig config;
    config.mocap_latency_s = mocap_latency_s;
    mocap::PoseFilter filter(config);
    PoseEstimate out;
    double worst = 0.0;
    for (int64_t ms = 0; ms <= 3000; ms += 2) {
      const int64_t t = ms * kMs;
      if (ms % 20 == 0) {
        filter.add_odometry({t, c.at(1e-3 * ms), c.speed_m_s, c.w_rad_s()});  // odom = map
      }
      if (ms % 8 == 0 && ms >= 40) {
        const Pose2 p = c.at(1e-3 * static_cast<double>(ms - 30));  // exposed 30 ms ago
        if (filter.add_mocap(t, {p.x_m, p.y_m, 0}, mocap::quat_from_yaw(p.yaw_rad), out) ==
                MocapVerdict::kAccepted &&
            ms > 500) {
          const Pose2 truth = c.at(sec(out.stamp_ns));
          worst = std::max(worst, std::hypot(out.pose.x_m - truth.x_m, out.pose.y_m - truth.y_m));
        }
      }
    }
    return worst;
  };
  EXPECT_LT(worst_error(0.030), 1e-4);
  EXPECT_GT(worst_error(0.0), 3e-3);
}

// End to end without sockets: a simulated Motive whose network adds 20 ms that NatNet does not
// report. The client's stamps are 20 ms late; mocap_latency_s = 20 ms puts them right.
TEST(PoseFilter, mocap_latency_s_removes_the_unreported_latency_of_the_simulated_motive) {
  const auto worst_error = [](double mocap_latency_s) {
    mocap::SimMotiveSettings s;
    s.unreported_latency_s = 0.020;
    s.latency_jitter_s = 0.002;
    s.tracking_loss_rate_hz = 0.0;
    World world(120.0, s);
    mocap::PoseFilterConfig c;
    c.mocap_latency_s = mocap_latency_s;
    mocap::PoseFilter filter(c);
    Errors err;
    double stamp_error_s = 0.0;
    for (const auto& e : world.run_until(6'000 * kMs)) {
      if (e.is_odometry) {
        filter.add_odometry(e.odometry);
        continue;
      }
      PoseEstimate out;
      if (filter.add_mocap(e.body.exposure_ns, vec(e.body), e.body.orientation_xyzw, out) ==
              MocapVerdict::kAccepted &&
          out.stamp_ns > 1'000 * kMs) {
        err.add(out, world.truth(out.stamp_ns));
      }
      // The client subtracts the jittered latency Motive reports: only the 20 ms remain.
      stamp_error_s = std::max(stamp_error_s, sec(e.body.arrival_ns - e.body.exposure_ns));
    }
    EXPECT_GT(err.outputs, 500u);
    EXPECT_LT(stamp_error_s, 0.007 + 1e-6);  // latency_s + jitter, never the unreported 20 ms
    std::printf("mocap_latency_s %.3f: max error %.2f mm\n", mocap_latency_s,
                1e3 * err.max_position_m);
    return err.max_position_m;
  };
  EXPECT_LT(worst_error(0.020), 0.001);  // measured 0.29 mm
  EXPECT_GT(worst_error(0.0), 0.004);    // measured 6.1 mm: 20 ms at 0.3 m/s
}

TEST(OdometryAligner, continues_from_the_fused_pose_and_grows_its_covariance) {
  mocap::OdometryAligner a({});
  // Before alignment: odometry through the initial correction (identity).
  auto e = a.add_odometry({0, {0, 0, 0}, 0, 0});
  EXPECT_EQ(e.pose.x_m, 0.0);
  EXPECT_GT(e.covariance[0], 0.2);
  // The fused pose says the robot is at (2, 1) facing +Y while odometry says (0, 0, 0).
  ASSERT_TRUE(a.align(0, {2.0, 1.0, kPi / 2}, {1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1e-4}));
  e = a.add_odometry({20 * kMs, {0.5, 0.0, 0.0}, 0.3, 0.0});  // 0.5 m forward in odom
  EXPECT_NEAR(e.pose.x_m, 2.0, 1e-9);
  EXPECT_NEAR(e.pose.y_m, 1.5, 1e-9);
  EXPECT_NEAR(e.pose.yaw_rad, kPi / 2, 1e-9);
  EXPECT_EQ(e.source, PoseSourceKind::kOdometry);
  // 0.5 m driven at 2 %/m: sigma 1 cm, variance 1e-4 on top of the fused 1e-6.
  EXPECT_NEAR(e.covariance[0], 1e-6 + 1e-4, 1e-9);
  EXPECT_FALSE(a.align(10'000 * kMs, {0, 0, 0}, {}));  // no odometry at that time
}

TEST(OutageLog, logs_each_outage_once_and_at_most_once_a_second) {
  mocap::OutageLog log(1'000'000'000);
  const auto s = [](double t) { return static_cast<int64_t>(t * 1e9); };
  EXPECT_TRUE(log.missed(s(0.5)));   // a start-up hiccup
  EXPECT_FALSE(log.missed(s(0.6)));  // the same outage
  log.sample();
  EXPECT_TRUE(log.missed(s(9.0)));   // a later outage is logged, not hidden behind the first
  log.sample();
  EXPECT_FALSE(log.missed(s(9.5), 3));  // within a second of the last line: counted only
  log.sample();
  EXPECT_TRUE(log.missed(s(10.1)));
  EXPECT_EQ(log.outages(), 4u);
  EXPECT_EQ(log.misses(), 7u);
}

TEST(OutageLog, a_long_outage_right_after_a_short_one_still_gets_its_line) {
  mocap::OutageLog log(1'000'000'000);
  const auto s = [](double t) { return static_cast<int64_t>(t * 1e9); };
  EXPECT_TRUE(log.missed(s(0.5)));
  log.sample();
  EXPECT_FALSE(log.missed(s(1.2)));  // a new outage, 0.7 s after the last line
  EXPECT_TRUE(log.missed(s(1.6)));   // still out once the second has passed: now its line
  EXPECT_FALSE(log.missed(s(2.7)));  // and only one
  EXPECT_EQ(log.outages(), 2u);
}
