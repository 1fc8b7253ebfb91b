// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "airpath_mocap/client_core.hpp"
#include "airpath_mocap/sim_motive_core.hpp"

namespace mocap = airpath::mocap;
namespace natnet = airpath::mocap::natnet;
using mocap::ClientSession;

namespace {

constexpr int64_t kMs = 1'000'000;
constexpr int64_t kS = 1'000'000'000;
const mocap::Ipv4Endpoint kClient{0x7F000001, 50000};

natnet::MessageId id_of(const std::vector<uint8_t>& d) {
  return static_cast<natnet::MessageId>(d[0] | (d[1] << 8));
}

// A client and a simulated Motive exchanging datagrams in memory.
struct Link {
  explicit Link(mocap::SimMotiveSettings s = {}, mocap::ClientSessionConfig c = {})
  : sim(prepare(s), 0), server(sim, 5.0), client(c) {}

  static mocap::SimMotiveSettings prepare(mocap::SimMotiveSettings s) {
    s.position_noise_m = 0.0;
    s.orientation_noise_rad = 0.0;
    return s;
  }

  // Delivers the client's requests to the server and the replies back to the client.
  void exchange(std::vector<std::vector<uint8_t>>& to_server, int64_t now) {
    for (size_t round = 0; round < 4 && !to_server.empty(); ++round) {
      std::vector<mocap::MotiveServerSession::Reply> replies;
      for (const auto& d : to_server) {
        server.handle(d, kClient, now, replies);
      }
      to_server.clear();
      for (const auto& r : replies) {
        client.handle(r.bytes, now, bodies, to_server);
      }
    }
  }

  void connect(int64_t now = 0) {
    std::vector<std::vector<uint8_t>> out;
    client.on_timer(now, out);
    exchange(out, now);
  }

  // Sends frame k to the client as it arrives 1 ms after it is due.
  natnet::DecodeError frame(uint64_t k) {
    natnet::FrameOfData f;
    if (!sim.make_frame(k, sim.due_ns(k), f)) {
      return {};
    }
    std::vector<uint8_t> bytes;
    natnet::encode_frame(f, sim.settings().version, bytes);
    std::vector<std::vector<uint8_t>> out;
    const natnet::DecodeError e = client.handle(bytes, sim.due_ns(k) + kMs, bodies, out);
    exchange(out, sim.due_ns(k) + kMs);
    return e;
  }

  mocap::MotiveSimulator sim;
  mocap::MotiveServerSession server;
  ClientSession client;
  std::vector<mocap::RigidBodyPose> bodies;
};

}  // namespace

TEST(ClientSession, connects_with_retries_then_learns_version_names_and_rate) {
  Link link;
  std::vector<std::vector<uint8_t>> out;
  link.client.on_timer(0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(id_of(out[0]), natnet::MessageId::kConnect);
  out.clear();
  link.client.on_timer(500 * kMs, out);  // before the retry period: nothing
  EXPECT_TRUE(out.empty());
  link.client.on_timer(1000 * kMs, out);  // connect_retry_s = 1 s
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(link.client.counters().connect_attempts, 2u);
  EXPECT_EQ(link.client.state(), ClientSession::State::kConnecting);

  link.exchange(out, 1000 * kMs);  // server info -> model definition and FrameRate requests
  EXPECT_EQ(link.client.state(), ClientSession::State::kStreaming);
  EXPECT_EQ(link.client.version(), (natnet::Version{4, 1, 0, 0}));
  ASSERT_TRUE(link.client.server().has_value());
  EXPECT_EQ(link.client.server()->sender.name, "Motive");
  EXPECT_TRUE(link.client.has_model_definitions());
  EXPECT_EQ(link.client.name_of(1), "kobuki");
  EXPECT_EQ(link.client.name_of(77), "rigid_body_77");
  EXPECT_FLOAT_EQ(link.client.frame_rate_hz(), 120.0F);
  EXPECT_EQ(link.server.counters().connects, 1u);
  EXPECT_EQ(link.server.counters().model_requests, 1u);
}

TEST(ClientSession, publishes_tracked_bodies_in_the_map_frame_with_their_names) {
  Link link;
  link.sim.add_ground_truth(0, mocap::Pose2{1.5, -0.5, 2.0}, 0.0, 0.0);
  link.connect();
  ASSERT_FALSE(link.frame(0));
  ASSERT_EQ(link.bodies.size(), 1u);
  const mocap::RigidBodyPose& b = link.bodies[0];
  EXPECT_EQ(b.id, 1);
  EXPECT_EQ(b.name, "kobuki");
  // The simulator wrote Motive Y-up; the client's conversion brings back the map pose.
  EXPECT_NEAR(b.position_m[0], 1.5, 1e-6);
  EXPECT_NEAR(b.position_m[1], -0.5, 1e-6);
  EXPECT_NEAR(b.position_m[2], 0.10, 1e-6);  // body_height_m
  EXPECT_NEAR(mocap::yaw_of(b.orientation_xyzw), 2.0, 1e-6);
  EXPECT_EQ(b.frame_number, static_cast<uint64_t>(mocap::MotiveSimulator::kFirstFrameNumber));
  // Latency from the camera stamps: transmit - mid-exposure = 5 ms; exposure = arrival - 5 ms.
  EXPECT_NEAR(link.client.system_latency_s(), 0.005, 2e-7);
  EXPECT_NEAR(static_cast<double>(b.arrival_ns - b.exposure_ns), 5e6, 300.0);
}

TEST(ClientSession, counts_gaps_and_drops_reordered_and_untracked_frames) {
  Link link;
  link.sim.add_ground_truth(0, mocap::Pose2{0.0, 0.0, 0.0}, 0.0, 0.0);
  link.connect();
  for (const uint64_t k : {0u, 1u, 2u, 5u, 6u}) {
    ASSERT_FALSE(link.frame(k));
  }
  const auto& c = link.client.counters();
  EXPECT_EQ(c.frames, 5u);
  EXPECT_EQ(c.frames_missing, 2u);  // 3 and 4
  EXPECT_EQ(c.gap_events, 1u);
  link.bodies.clear();
  ASSERT_FALSE(link.frame(4));  // late arrival: not published over the fresher frame 6
  EXPECT_EQ(c.out_of_order, 1u);
  EXPECT_TRUE(link.bodies.empty());

  // Ground truth goes stale: the body is sent untracked and must not be published.
  link.bodies.clear();
  ASSERT_FALSE(link.frame(120));  // 1 s later, ground_truth_timeout_s = 0.5 s
  EXPECT_TRUE(link.bodies.empty());
  EXPECT_EQ(c.bodies_untracked, 1u);
}

TEST(ClientSession, rejected_datagrams_are_counted_by_kind) {
  Link link;
  link.connect();
  natnet::FrameOfData f;
  ASSERT_TRUE(link.sim.make_frame(0, 0, f));
  std::vector<uint8_t> bytes;
  natnet::encode_frame(f, {4, 1, 0, 0}, bytes);
  std::vector<std::vector<uint8_t>> out;
  auto cut = bytes;
  cut.resize(bytes.size() - 3);
  EXPECT_EQ(link.client.handle(cut, 0, link.bodies, out).kind,
            natnet::DecodeErrorKind::kLengthMismatch);
  auto bad_tag = bytes;
  bad_tag.back() = 9;
  EXPECT_EQ(link.client.handle(bad_tag, 0, link.bodies, out).kind,
            natnet::DecodeErrorKind::kBadEndTag);
  EXPECT_EQ(link.client.handle(std::vector<uint8_t>{7}, 0, link.bodies, out).kind,
            natnet::DecodeErrorKind::kTooShort);
  const auto& c = link.client.counters();
  EXPECT_EQ(c.decode_errors_total(), 3u);
  EXPECT_EQ(c.decode_errors[static_cast<size_t>(natnet::DecodeErrorKind::kBadEndTag)], 1u);
  EXPECT_EQ(c.frames, 0u);
  EXPECT_TRUE(link.bodies.empty());
}

TEST(ClientSession, frames_before_server_info_wait_unless_the_version_is_forced) {
  mocap::SimMotiveSettings s;
  s.version = {3, 1, 0, 0};
  Link plain(s);
  plain.sim.add_ground_truth(0, {}, 0, 0);
  ASSERT_FALSE(plain.frame(0));
  EXPECT_EQ(plain.client.counters().frames_before_server_info, 1u);
  EXPECT_TRUE(plain.bodies.empty());

  mocap::ClientSessionConfig forced;
  forced.forced_version = {3, 1, 0, 0};
  Link told(s, forced);
  told.sim.add_ground_truth(0, {}, 0, 0);
  ASSERT_FALSE(told.frame(0));
  EXPECT_EQ(told.bodies.size(), 1u);
  EXPECT_EQ(told.bodies[0].name, "rigid_body_1");  // no model definitions without a server
}

TEST(ClientSession, natnet_2_9_server_is_parsed_with_its_own_version) {
  mocap::SimMotiveSettings s;
  s.version = {2, 9, 0, 0};
  s.app_version = {1, 9, 0, 0};
  Link link(s);
  link.sim.add_ground_truth(0, mocap::Pose2{0.3, 0.2, -1.0}, 0, 0);
  link.connect();
  EXPECT_EQ(link.client.version(), (natnet::Version{2, 9, 0, 0}));
  EXPECT_FALSE(link.client.server()->has_connection_info);  // the 264-byte form
  ASSERT_FALSE(link.frame(0));
  ASSERT_EQ(link.bodies.size(), 1u);
  EXPECT_NEAR(mocap::yaw_of(link.bodies[0].orientation_xyzw), -1.0, 1e-6);
  EXPECT_EQ(link.client.system_latency_s(), 0.0);  // no camera stamps before 3.0
}

TEST(ClientSession, unicast_sends_keepalives_and_echoes_and_reconnects_after_silence) {
  mocap::ClientSessionConfig c;
  c.unicast = true;
  Link link({}, c);
  link.connect();
  std::vector<std::vector<uint8_t>> out;
  link.client.on_timer(100 * kMs, out);
  // Keep-alive and echo fall due at the server info; the model definitions are in.
  size_t keepalives = 0, echoes = 0;
  for (const auto& d : out) {
    keepalives += id_of(d) == natnet::MessageId::kKeepAlive;
    echoes += id_of(d) == natnet::MessageId::kEchoRequest;
  }
  EXPECT_EQ(keepalives, 1u);
  EXPECT_EQ(echoes, 1u);
  link.exchange(out, 100 * kMs + 40'000);  // echo round trip of 40 us
  ASSERT_TRUE(link.client.network_delay_s().has_value());
  EXPECT_NEAR(*link.client.network_delay_s(), 20e-6, 1e-9);
  EXPECT_EQ(link.server.counters().keepalives, 1u);
  auto count = [&](natnet::MessageId id) {
    return std::count_if(out.begin(), out.end(), [&](const auto& d) { return id_of(d) == id; });
  };
  out.clear();
  link.client.on_timer(600 * kMs, out);
  EXPECT_EQ(count(natnet::MessageId::kKeepAlive), 0);  // next keep-alive due at 1.1 s
  // Echoes every 0.1 s until 8 round trips are known, then every echo_period_s.
  EXPECT_EQ(count(natnet::MessageId::kEchoRequest), 1);
  out.clear();
  link.client.on_timer(1100 * kMs, out);
  EXPECT_EQ(count(natnet::MessageId::kKeepAlive), 1);
  out.clear();
  // No datagram for server_timeout_s = 3 s: connect again.
  link.client.on_timer(4 * kS, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(id_of(out[0]), natnet::MessageId::kConnect);
  EXPECT_EQ(link.client.state(), ClientSession::State::kConnecting);
  EXPECT_EQ(link.client.counters().reconnects, 1u);
}

TEST(MotiveServerSession, forgets_unicast_clients_that_stop_sending_keepalives) {
  mocap::MotiveSimulator sim({}, 0);
  mocap::MotiveServerSession server(sim, 5.0);
  std::vector<mocap::MotiveServerSession::Reply> replies;
  server.handle(natnet::encode({natnet::MessageId::kConnect, natnet::ConnectRequest{}}, {}),
                kClient, 0, replies);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(id_of(replies[0].bytes), natnet::MessageId::kServerInfo);
  EXPECT_EQ(replies[0].bytes.size(), 4u + 279u);
  EXPECT_EQ(server.clients(4 * kS).size(), 1u);
  server.handle(natnet::encode({natnet::MessageId::kKeepAlive, natnet::Empty{}}, {}), kClient,
                4 * kS, replies);
  EXPECT_EQ(server.clients(8 * kS).size(), 1u);
  EXPECT_EQ(server.clients(9500 * kMs).size(), 0u);
  // Garbage is ignored and counted, an unknown request gets NAT_UNRECOGNIZED_REQUEST.
  replies.clear();
  server.handle(std::vector<uint8_t>{1, 2, 3}, kClient, 0, replies);
  EXPECT_EQ(server.counters().decode_errors, 1u);
  server.handle(natnet::encode({natnet::MessageId::kRequest, natnet::Request{"TimelinePlay"}}, {}),
                kClient, 0, replies);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(id_of(replies[0].bytes), natnet::MessageId::kUnrecognizedRequest);
}
