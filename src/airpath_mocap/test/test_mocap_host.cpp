// Copyright 2026 airpath developers. Apache-2.0.
// The NatNet client and the simulated Motive as components in one host, over real UDP on a
// loopback address of this test alone: every frame sent arrives, in order, with the right pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "system_world.hpp"

namespace mocap = airpath::mocap;
namespace core = airpath::core;
namespace msg = airpath::msg;
using mocap::test::HostThread;
using mocap::test::instance;
using mocap::test::TestWorld;

namespace {

struct Received {
  int32_t id;
  std::string name;
  uint64_t frame;
  int64_t stamp_ns;
  double x, y, z, yaw, latency_s;
};

struct Case {
  const char* version;
  double rate_hz;
  const char* transport;
  int salt;
};

void stream_and_check(const Case& c) {
  const int domain = mocap::test::test_domain_id();
  const std::string addr = mocap::test::test_loopback_address(c.salt);
  const int data_port = 20000 + static_cast<int>(getpid() % 20000) + c.salt;
  TestWorld world(domain);
  core::QosSpec all = core::qos_profile("sensor");
  all.depth = 4000;  // this test keeps every frame to check for gaps
  core::Reader<msg::MocapRigidBody> bodies(world.participant(), "mocap/rigid_body", all);
  core::Reader<msg::Diagnostics> diagnostics(world.participant(), "diagnostics",
                                             core::qos_profile("state"));
  world.start();

  core::ProcessSpec spec;
  spec.name = "mocap";
  spec.domain_id = domain;
  spec.threads = 2;
  const std::string common = "local_address: " + addr + ", transport: " + c.transport +
                             ", data_port: " + std::to_string(data_port) +
                             ", diagnostics_period_s: 0.25";
  spec.instances.push_back(instance("sim_motive", "airpath_mocap::SimMotive",
                                    "{" + common + ", natnet_version: '" + c.version +
                                        "', rate_hz: " + std::to_string(c.rate_hz) +
                                        ", extra_static_bodies: 2, tracking_loss_rate_hz: 0}"));
  spec.instances.push_back(instance("natnet_client", "airpath_mocap::NatnetClient",
                                    "{" + common + ", server_address: " + addr + "}"));
  HostThread host(spec);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  std::vector<Received> got;
  bodies.take([&](const msg::MocapRigidBody& m, const dds_sample_info_t&) {
    got.push_back({m.id, m.name, m.frame_number, m.header.stamp_ns, m.position_m[0],
                   m.position_m[1], m.position_m[2],
                   mocap::yaw_of({m.orientation_xyzw[0], m.orientation_xyzw[1],
                                  m.orientation_xyzw[2], m.orientation_xyzw[3]}),
                   m.latency_s});
  });
  std::map<std::string, std::map<std::string, std::string>> diag;
  diagnostics.read([&](const msg::Diagnostics& d, const dds_sample_info_t&) {
    for (uint32_t i = 0; i < d.values._length; ++i) {
      diag[d.name][d.values._buffer[i].key] = d.values._buffer[i].value;
    }
  });
  EXPECT_EQ(host.stop(), 0);
  world.stop();

  // Every rigid body id is an instance of its own, named from the model definitions.
  std::map<int32_t, std::string> names;
  std::vector<Received> robot;
  for (const auto& r : got) {
    names[r.id] = r.name;
    if (r.id == 1) {
      robot.push_back(r);
    }
  }
  EXPECT_EQ(names,
            (std::map<int32_t, std::string>{{1, "kobuki"}, {100, "static_0"}, {101, "static_1"}}));
  ASSERT_GT(robot.size(), static_cast<size_t>(c.rate_hz));  // more than a second of frames

  // No gaps end to end (sim -> UDP -> client -> DDS): consecutive frame numbers, each once.
  std::set<uint64_t> frames;
  for (const auto& r : robot) {
    frames.insert(r.frame);
  }
  EXPECT_EQ(frames.size(), robot.size()) << "duplicated frames";
  EXPECT_EQ(*frames.rbegin() - *frames.begin() + 1, frames.size()) << "missing frames";
  // Rate received = rate sent: frames over the span of their exposure stamps.
  const auto [lo, hi] =
      std::minmax_element(robot.begin(), robot.end(),
                          [](const Received& a, const Received& b) { return a.frame < b.frame; });
  const double span_s = 1e-9 * static_cast<double>(hi->stamp_ns - lo->stamp_ns);
  const double rate = static_cast<double>(robot.size() - 1) / span_s;
  EXPECT_NEAR(rate, c.rate_hz, 0.02 * c.rate_hz);
  std::printf("NatNet %s %s: %zu frames of rigid body 1 at %.2f Hz (sent %.0f Hz)\n", c.version,
              c.transport, robot.size(), rate, c.rate_hz);

  // The pose is the ground truth at the exposure time, in the map frame (sim noise 0.2 mm).
  // Before 3.0 frames carry no camera stamps: the client can only stamp the arrival, which is
  // the simulator's 5 ms latency after the exposure.
  const int64_t unknown_latency_ns = c.version[0] < '3' ? 5'000'000 : 0;
  double worst_m = 0.0, worst_rad = 0.0;
  for (const auto& r : robot) {
    const mocap::Pose2 t = world.truth(r.stamp_ns - unknown_latency_ns);
    worst_m = std::max(worst_m, std::hypot(r.x - t.x_m, r.y - t.y_m));
    worst_rad = std::max(worst_rad, std::abs(mocap::wrap_angle(r.yaw - t.yaw_rad)));
    EXPECT_NEAR(r.z, 0.10, 0.002);
    EXPECT_GT(r.latency_s, 0.0);
  }
  // 5 mm at 0.3 m/s allows 16 ms of stamp error: a descheduled receive thread on this busy
  // machine, not a frame error (a wrong axis would be metres off). The stamp arithmetic itself
  // is checked exactly in test_client_core.
  std::printf("worst pose error %.2f mm, %.4f rad\n", 1e3 * worst_m, worst_rad);
  EXPECT_LT(worst_m, 0.005);
  EXPECT_LT(worst_rad, 0.01);

  // The client's own counters agree: nothing missing, nothing rejected.
  const auto& d = diag["natnet_client"];
  EXPECT_EQ(d.at("state"), "streaming");
  EXPECT_EQ(d.at("frames_missing"), "0");
  EXPECT_EQ(d.at("decode_errors"), "0");
  EXPECT_EQ(d.at("natnet_version").substr(0, 3), c.version);
  EXPECT_EQ(diag["sim_motive"].at("send_failures"), "0");
}

}  // namespace

TEST(MocapHost, client_receives_every_frame_of_the_simulator_unicast_120_hz_natnet_4_1) {
  stream_and_check({"4.1", 120.0, "unicast", 3});
}

TEST(MocapHost, client_receives_every_frame_of_the_simulator_unicast_360_hz_natnet_3_0) {
  stream_and_check({"3.0", 360.0, "unicast", 4});
}

TEST(MocapHost, client_receives_every_frame_of_the_simulator_multicast_on_loopback_natnet_2_9) {
  stream_and_check({"2.9", 120.0, "multicast", 5});
}
