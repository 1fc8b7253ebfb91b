// Copyright 2026 airpath developers. Apache-2.0.
//
// bench_mocap: NatNet decoding throughput (3.0 and 4.1, 10 rigid bodies) and the latency from a
// frame datagram arriving at the NatNet client to the fused Pose2D sample at a reader.
// Ratios are measured side by side in one run (this 2-core machine is noisy): decode against a
// copy of the same bytes, 4.1 against 3.0, and latency against the 360 Hz mocap period.
//
//   bench_mocap [--quick]
//
// The latency part runs the real components (NatnetClient, PoseFusion) in a host; the bench
// itself plays Motive on a loopback address, with transmit stamp = mid-exposure stamp and no
// clock probing, so the client stamps each rigid body with the datagram's arrival time and
// (reader time - Pose2D stamp) is exactly datagram-arrival -> fused-pose latency.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "airpath_core/host.hpp"
#include "airpath_mocap/natnet_core.hpp"
#include "airpath_mocap/sim_motive_core.hpp"
#include "airpath_mocap/udp.hpp"

namespace natnet = airpath::mocap::natnet;
namespace mocap = airpath::mocap;
namespace core = airpath::core;
namespace msg = airpath::msg;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A frame like Motive's for 10 tracked rigid bodies with 4 markers each.
std::vector<uint8_t> ten_body_frame(const natnet::Version& v) {
  mocap::SimMotiveSettings s;
  s.version = v;
  s.extra_static_bodies = 9;
  mocap::MotiveSimulator sim(s, 0);
  sim.add_ground_truth(0, {0.5, 0.5, 0.3}, 0.0, 0.0);
  natnet::FrameOfData f;
  sim.make_frame(10, sim.due_ns(10), f);
  // Labeled markers for every body, as Motive streams them.
  for (const auto& rb : f.rigid_bodies) {
    for (int i = 1; i <= 4; ++i) {
      natnet::LabeledMarker lm;
      lm.id = (rb.id << 16) | i;
      lm.position_m = rb.position_m;
      lm.size_m = 0.014F;
      f.labeled_markers.push_back(lm);
    }
  }
  std::vector<uint8_t> bytes;
  natnet::encode_frame(f, v, bytes);
  return bytes;
}

struct DecodeResult {
  double frames_per_s;
  double copies_per_s;
  size_t bytes;
};

DecodeResult bench_decode(const natnet::Version& v, double seconds) {
  const std::vector<uint8_t> bytes = ten_body_frame(v);
  natnet::FrameOfData f;
  // Interleave decode and copy batches so both see the same machine load.
  uint64_t decoded = 0, copied = 0;
  double t_decode = 0, t_copy = 0;
  std::vector<uint8_t> sink(bytes.size());
  uint64_t checksum = 0;
  const auto start = Clock::now();
  while (seconds_since(start) < seconds) {
    auto t0 = Clock::now();
    for (int i = 0; i < 2000; ++i) {
      if (natnet::decode_frame(bytes, v, f)) {
        std::fprintf(stderr, "bench_mocap: decode failed\n");
        std::exit(1);
      }
      checksum += static_cast<uint64_t>(f.rigid_bodies.size());
    }
    t_decode += seconds_since(t0);
    decoded += 2000;
    t0 = Clock::now();
    for (int i = 0; i < 2000; ++i) {
      std::memcpy(sink.data(), bytes.data(), bytes.size());
      checksum += sink[static_cast<size_t>(i) % sink.size()];
    }
    t_copy += seconds_since(t0);
    copied += 2000;
  }
  if (checksum == 42) {
    std::printf(" ");  // keep the loops
  }
  return {static_cast<double>(decoded) / t_decode, static_cast<double>(copied) / t_copy,
          bytes.size()};
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

struct LatencyResult {
  std::vector<double> to_rigid_body_s;  // arrival -> MocapRigidBody at a reader
  std::vector<double> to_pose_s;        // arrival -> fused Pose2D at a reader
  std::vector<double> tick_age_s;       // age of the pose a 50 Hz control tick reads
  uint64_t frames_sent = 0;
};

LatencyResult bench_latency(double rate_hz, double seconds) {
  const int domain = 1 + static_cast<int>(getpid() % 200);
  const std::string addr =
      "127.78." + std::to_string((getpid() >> 8) & 0xFF) + "." + std::to_string(1 + getpid() % 250);
  const uint32_t local = *mocap::parse_ipv4(addr);

  // The bench's side of DDS: odometry for the fusion, readers timing the outputs.
  core::Participant participant(domain);
  core::Clock clock;
  core::Executor exec(participant, clock, 1);
  core::Strand& strand = exec.create_strand("bench");
  LatencyResult result;
  std::mutex mutex;
  core::Reader<msg::MocapRigidBody> bodies(
      participant, "mocap/rigid_body", core::qos_profile("sensor"), exec, strand,
      [&](const msg::MocapRigidBody& m, const dds_sample_info_t&) {
        std::lock_guard l(mutex);
        result.to_rigid_body_s.push_back(1e-9 *
                                         static_cast<double>(clock.now_ns() - m.header.stamp_ns));
      });
  core::Reader<msg::Pose2D> poses(
      participant, "robot/pose", core::qos_profile("pose"), exec, strand,
      [&](const msg::Pose2D& p, const dds_sample_info_t&) {
        if (p.source != airpath_msg_POSE_SOURCE_FUSED) {
          return;
        }
        std::lock_guard l(mutex);
        result.to_pose_s.push_back(1e-9 * static_cast<double>(clock.now_ns() - p.header.stamp_ns));
      });
  core::Reader<msg::Pose2D> control(participant, "robot/pose", core::qos_profile("pose"));
  core::Timer control_tick(exec, strand, 20'000'000, [&] {
    const int64_t now = clock.now_ns();
    control.read([&](const msg::Pose2D& p, const dds_sample_info_t&) {
      if (p.source != airpath_msg_POSE_SOURCE_FUSED) {
        return;
      }
      std::lock_guard l(mutex);
      result.tick_age_s.push_back(1e-9 * static_cast<double>(now - p.header.stamp_ns));
    });
  });
  core::Writer<msg::Odometry> odometry(participant, "robot/odometry", core::qos_profile("sensor"),
                                       &clock);
  const int64_t t0 = clock.now_ns();
  core::Timer odom_timer(exec, strand, 20'000'000, [&] {
    msg::Odometry o{};
    o.header.stamp_ns = clock.now_ns();
    o.header.frame_id = const_cast<char*>("odom");
    const double t = 1e-9 * static_cast<double>(o.header.stamp_ns - t0);
    o.x_m = 0.2 * t;  // 0.2 m/s straight ahead, odom = map
    o.v_m_s = 0.2;
    odometry.write(o);
  });
  exec.set_active(strand, true);
  std::thread spinner([&] { exec.spin(); });

  // The components under test.
  core::ProcessSpec spec;
  spec.name = "bench";
  spec.domain_id = domain;
  spec.threads = 2;
  core::InstanceSpec client;
  client.name = "natnet_client";
  client.type = "airpath_mocap::NatnetClient";
  client.params = YAML::Load("{server_address: " + addr + ", local_address: " + addr +
                             ", transport: unicast, echo_period_s: 0}");
  core::InstanceSpec fusion;
  fusion.name = "pose_fusion";
  fusion.type = "airpath_mocap::PoseFusion";
  spec.instances = {client, fusion};
  core::Host host(spec, core::ComponentIndex());
  std::thread host_thread([&] { host.run(0.0); });

  // Motive, played by this thread: frames of one body at 'rate_hz', transmit = mid-exposure.
  mocap::SimMotiveSettings s;
  s.version = {4, 1, 0, 0};
  s.rate_hz = rate_hz;
  s.latency_s = 0.0;
  s.multicast = false;
  s.tracking_loss_rate_hz = 0.0;
  mocap::UdpSocket command = mocap::UdpSocket::bind({local, natnet::kCommandPort});
  mocap::UdpSocket data = mocap::UdpSocket::bind({local, natnet::kDataPort});
  const int64_t start = clock.now_ns();
  mocap::MotiveSimulator sim(s, start);
  mocap::MotiveServerSession server(sim, 5.0);
  std::vector<uint8_t> datagram;
  std::vector<mocap::MotiveServerSession::Reply> replies;
  std::vector<uint8_t> buf(65536);
  natnet::FrameOfData frame;
  uint64_t k = 0;
  const int64_t end = start + static_cast<int64_t>((seconds + 0.5) * 1e9);
  while (clock.now_ns() < end) {
    const int64_t now = clock.now_ns();
    while (sim.due_ns(k) <= now) {
      const int64_t due = sim.due_ns(k);
      sim.add_ground_truth(due, {0.2 * 1e-9 * static_cast<double>(due - t0), 0.0, 0.0}, 0.2, 0.0);
      if (sim.make_frame(k, due, frame)) {  // transmit stamp = due = mid-exposure
        natnet::encode_frame(frame, s.version, datagram);
        for (const auto& c : server.clients(now)) {
          data.send_to(datagram, c);
        }
        ++result.frames_sent;
      }
      ++k;
    }
    pollfd p{command.fd(), POLLIN, 0};
    const int64_t wait_ms = std::max<int64_t>(0, (sim.due_ns(k) - clock.now_ns()) / 1'000'000);
    if (::poll(&p, 1, static_cast<int>(wait_ms)) > 0) {
      sockaddr_in from{};
      socklen_t len = sizeof(from);
      const ssize_t n = ::recvfrom(command.fd(), buf.data(), buf.size(), MSG_DONTWAIT,
                                   reinterpret_cast<sockaddr*>(&from), &len);
      if (n > 0) {
        replies.clear();
        server.handle(std::span<const uint8_t>(buf.data(), static_cast<size_t>(n)),
                      {ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)}, clock.now_ns(), replies);
        for (const auto& r : replies) {
          command.send_to(r.bytes, r.to);
        }
      }
    }
  }
  host.stop(0);
  host_thread.join();
  exec.stop();
  spinner.join();
  exec.set_active(strand, false);
  // Drop the first half second (connection, initialisation).
  std::lock_guard l(mutex);
  const size_t skip_bodies =
      std::min(result.to_rigid_body_s.size(), static_cast<size_t>(rate_hz / 2));
  result.to_rigid_body_s.erase(
      result.to_rigid_body_s.begin(),
      result.to_rigid_body_s.begin() + static_cast<std::ptrdiff_t>(skip_bodies));
  const size_t skip_poses = std::min(result.to_pose_s.size(), static_cast<size_t>(rate_hz / 2));
  result.to_pose_s.erase(result.to_pose_s.begin(),
                         result.to_pose_s.begin() + static_cast<std::ptrdiff_t>(skip_poses));
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  if (argc > 2 || (argc == 2 && !quick)) {
    std::fprintf(stderr, "usage: bench_mocap [--quick]\n");
    return 2;
  }
  const double decode_s = quick ? 0.2 : 1.5;
  const double latency_s = quick ? 1.5 : 6.0;
  const double rate_hz = 360.0;

  const DecodeResult d30 = bench_decode({3, 0, 0, 0}, decode_s);
  const DecodeResult d41 = bench_decode({4, 1, 0, 0}, decode_s);
  std::printf("\nNatNet decoding, 10 rigid bodies + 40 labeled markers per frame\n");
  std::printf("%-8s %8s %16s %18s %20s\n", "version", "bytes", "frames/s", "vs memcpy (x)",
              "headroom at 360 Hz");
  for (const auto& [name, r] : {std::pair{"3.0", d30}, std::pair{"4.1", d41}}) {
    std::printf("%-8s %8zu %16.0f %18.3f %20.0f\n", name, r.bytes, r.frames_per_s,
                r.copies_per_s / r.frames_per_s, r.frames_per_s / rate_hz);
  }
  std::printf("ratio 4.1 / 3.0 decode rate: %.3f\n", d41.frames_per_s / d30.frames_per_s);

  const LatencyResult l = bench_latency(rate_hz, latency_s);
  const double period = 1.0 / rate_hz;
  std::printf(
      "\nLatency from a frame datagram arriving to the sample at a reader (%.0f Hz, %.1f s, %llu "
      "frames sent)\n",
      rate_hz, latency_s, static_cast<unsigned long long>(l.frames_sent));
  std::printf("%-32s %8s %12s %12s %16s %16s\n", "stage", "samples", "median ms", "p99 ms",
              "median/period", "p99/period");
  for (const auto& [name, v] : {std::pair{"arrival -> MocapRigidBody", &l.to_rigid_body_s},
                                std::pair{"arrival -> fused Pose2D", &l.to_pose_s}}) {
    std::printf("%-32s %8zu %12.3f %12.3f %16.3f %16.3f\n", name, v->size(),
                1e3 * percentile(*v, 0.5), 1e3 * percentile(*v, 0.99), percentile(*v, 0.5) / period,
                percentile(*v, 0.99) / period);
  }
  const auto within = std::count_if(l.tick_age_s.begin(), l.tick_age_s.end(),
                                    [&](double a) { return a <= period + 0.002; });
  std::printf("\n50 Hz control tick reading robot/pose (keep last 1): %zu reads\n",
              l.tick_age_s.size());
  std::printf(
      "age median/period %.3f, p99/period %.3f, max/period %.3f; within one period + 2 ms: %.1f "
      "%%\n",
      percentile(l.tick_age_s, 0.5) / period, percentile(l.tick_age_s, 0.99) / period,
      l.tick_age_s.empty() ? 0.0
                           : *std::max_element(l.tick_age_s.begin(), l.tick_age_s.end()) / period,
      l.tick_age_s.empty()
          ? 0.0
          : 100.0 * static_cast<double>(within) / static_cast<double>(l.tick_age_s.size()));
  if (l.to_pose_s.empty()) {
    std::fprintf(stderr, "bench_mocap: no fused pose arrived\n");
    return 1;
  }
  std::printf("fusion stage share of the median: %.3f\n",
              1.0 - percentile(l.to_rigid_body_s, 0.5) / percentile(l.to_pose_s, 0.5));
  return 0;
}
