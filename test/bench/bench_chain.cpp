// Copyright 2026 airpath developers. Apache-2.0.
// bench_chain: how long a motion-capture measurement takes to become Kobuki command bytes, and
// what the deploy/sim.yaml host costs.
//
// (1) Latency. One host in this process runs the real chain: sim_motive (multicast NatNet on
// loopback) -> natnet_client -> pose_fusion -> path_follower -> kobuki_driver -> pty. The robot
// end of the pty is a SimKobukiCore driven here, so the arrival of every BaseControl is stamped
// where it leaves the driver, and its truth feeds sim/ground_truth (what sim_motive streams).
// This program also joins the NatNet multicast group and stamps every datagram as it arrives
// on loopback (= when it left the server), and listens to mocap/rigid_body (frame number ->
// exposure stamp), robot/pose (when each pose was available, and its stamp) and control/cmd_vel
// (each tick's own time; the pose it used is the newest that had arrived by then).
// Chain latency, excluding the wait for the next 50 Hz tick:
//   (pose available - datagram left) + (command bytes on the pty - the tick that computed them).
// Late ticks: a command published more than 1 ms (5 ms) after its tick's grid time.
// (2) Cost: `airpath run deploy/sim.yaml --process sim` as a child, its peak RSS and CPU time
// from wait4(2), over one full simulated run.
// Prints the numbers and PASS/FAIL against the target p99 <= 1 ms; timing is never asserted in
// unit tests.
#include <sys/resource.h>
#include <sys/wait.h>
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "airpath_core/endpoint.hpp"
#include "airpath_core/host.hpp"
#include "airpath_kobuki/protocol_core.hpp"
#include "airpath_kobuki/serial_port.hpp"
#include "airpath_kobuki/sim_core.hpp"
#include "airpath_mocap/natnet_core.hpp"
#include "airpath_mocap/udp.hpp"
#include "airpath_msgs/msg/MocapRigidBody.hpp"
#include "airpath_msgs/msg/Pose2D.hpp"
#include "airpath_msgs/msg/Trajectory.hpp"
#include "airpath_msgs/msg/VelocityCommand.hpp"
#include "airpath_planning/spline_core.hpp"
#include "airpath_planning/trajectory_core.hpp"

using namespace airpath;  // NOLINT

namespace {

constexpr uint16_t kDataPort = 1911;
constexpr uint16_t kCommandPort = 1910;
constexpr const char* kGroup = "239.255.42.91";

double percentile(std::vector<double> v, double q) {
  if (v.empty()) {
    return std::nan("");
  }
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

/// Everything stamped during the latency run, on one clock (the host's: same epoch, rate 1).
struct Stamps {
  std::mutex mutex;
  std::map<int32_t, int64_t> datagram_ns;        ///< frame number -> arrival on loopback
  std::map<int64_t, int32_t> frame_of_stamp;     ///< exposure stamp -> frame number
  struct Arrival {
    int64_t arrival_ns;
    int64_t stamp_ns;
  };
  std::vector<Arrival> poses;                    ///< robot/pose samples in arrival order
  std::vector<int64_t> ticks;                    ///< tick start of each command (its stamp)
  std::vector<int64_t> command_arrivals_ns;      ///< when this process's reader got each
  std::vector<int64_t> base_control_ns;          ///< arrival of each BaseControl on the pty
};

/// The robot end of the pty: a SimKobukiCore stepped every 20 ms of this clock; publishes its
/// truth on sim/ground_truth and stamps every BaseControl as it arrives.
class PtyRobot {
 public:
  PtyRobot(const kobuki::Pty& pty, const core::Clock& clock, core::Writer<msg::Pose2D>& truth,
           Stamps& stamps)
  : fd_(pty.master_fd()), clock_(clock), truth_(truth), stamps_(stamps),
    sim_(kobuki::SimKobukiCore::Config{}, clock.now_ns()) {
    thread_ = std::thread([this] { run(); });
  }
  ~PtyRobot() {
    stop_ = true;
    thread_.join();
  }

 private:
  void run() {
    kobuki::PacketFinder finder;
    std::vector<kobuki::Command> commands;
    std::vector<uint8_t> buf(512);
    int64_t next = clock_.now_ns();
    while (!stop_) {
      const int64_t now = clock_.now_ns();
      if (now >= next) {
        (void)kobuki::write_bytes(fd_, sim_.step(now));
        publish_truth(now);
        next += 20'000'000;
        continue;
      }
      // Sleeps in poll() until bytes arrive or the next feedback packet is due.
      pollfd p{fd_, POLLIN, 0};
      const int wait_ms = static_cast<int>((next - now) / 1'000'000) + 1;
      if (::poll(&p, 1, wait_ms) <= 0 || (p.revents & POLLIN) == 0) {
        continue;
      }
      const ssize_t n = ::read(fd_, buf.data(), buf.size());
      const int64_t arrival = clock_.now_ns();
      if (n <= 0) {
        continue;
      }
      const std::span<const uint8_t> bytes(buf.data(), static_cast<size_t>(n));
      sim_.receive(bytes, arrival);
      finder.feed(bytes, [&](std::span<const uint8_t> payload) {
        commands.clear();
        kobuki::decode_commands(payload, commands, finder.counts());
        for (const kobuki::Command& c : commands) {
          if (std::holds_alternative<kobuki::BaseControl>(c)) {
            std::lock_guard l(stamps_.mutex);
            stamps_.base_control_ns.push_back(arrival);
          }
        }
      });
    }
  }

  void publish_truth(int64_t now) {
    const kobuki::SimTruth& t = sim_.truth();
    msg::Pose2D p{};
    p.header.stamp_ns = now;
    p.header.frame_id = const_cast<char*>("map");
    p.x_m = t.x_m;
    p.y_m = t.y_m;
    p.yaw_rad = t.yaw_rad;
    p.v_m_s = t.v_m_s;
    p.w_rad_s = t.w_rad_s;
    p.source = airpath_msg_POSE_SOURCE_GROUND_TRUTH;
    truth_.write(p);
  }

  int fd_;
  const core::Clock& clock_;
  core::Writer<msg::Pose2D>& truth_;
  Stamps& stamps_;
  kobuki::SimKobukiCore sim_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// A gentle path from the robot's start, 4 m long: y = 0.25 sin(2 pi x / 3).
void make_trajectory(std::vector<planning::TrajectorySample>& samples, msg::Trajectory& out) {
  std::vector<planning::PathSample> path;
  const int n = 800;
  for (int i = 0; i <= n; ++i) {
    const double x = 4.0 * i / n;
    planning::PathSample s;
    s.x_m = x;
    const double k = 2.0 * std::numbers::pi / 3.0;  // wave number, 1/m
    s.y_m = 0.25 * std::sin(k * x);
    const double dy = 0.25 * k * std::cos(k * x);
    const double ddy = -0.25 * k * k * std::sin(k * x);
    s.yaw_rad = std::atan2(dy, 1.0);
    s.kappa_1_m = ddy / std::pow(1.0 + dy * dy, 1.5);
    s.s_m = i == 0 ? 0.0
                   : path.back().s_m + std::hypot(x - path.back().x_m, s.y_m - path.back().y_m);
    path.push_back(s);
  }
  samples = planning::time_parametrise(path, planning::TrajectoryLimits{});
  out = msg::Trajectory{};
  out.header.frame_id = const_cast<char*>("map");
  out.trajectory_id = 1;
  out.stroke_id = 1;
  out.length_m = samples.back().s_m;
  out.duration_s = samples.back().t_s;
}

struct LatencyResult {
  std::vector<double> chain_ms;          ///< excluding the wait for the tick
  std::vector<double> mocap_to_pose_ms;  ///< datagram left -> pose available
  std::vector<double> tick_to_bytes_ms;  ///< tick -> command bytes on the pty
  std::vector<double> with_wait_ms;      ///< datagram left -> command bytes, tick wait included
  std::vector<double> tick_late_ms;      ///< each tick after its grid time
  std::vector<double> tick_to_bus_ms;    ///< tick -> the command reached a reader in-process
  size_t ticks = 0;
  size_t late_1ms = 0;
  size_t late_5ms = 0;
  size_t from_odometry = 0;  ///< ticks whose pose was an odometry update, not a mocap frame
  size_t datagrams = 0;
};

core::InstanceSpec instance(const std::string& name, const std::string& type,
                            const std::string& params) {
  core::InstanceSpec i;
  i.name = name;
  i.type = type;
  i.params = YAML::Load(params);
  return i;
}

LatencyResult run_latency(double seconds, dds_domainid_t domain, const std::string& controller,
                          size_t threads) {
  const int64_t epoch = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  core::Clock clock(1.0, epoch);
  Stamps stamps;
  kobuki::Pty pty;
  core::Participant participant(domain);
  core::Writer<msg::Pose2D> truth(participant, "sim/ground_truth", core::qos_profile("sensor"),
                                  &clock);
  PtyRobot robot(pty, clock, truth, stamps);

  // The path, latched: the follower gets it whenever it matches.
  std::vector<planning::TrajectorySample> samples;
  msg::Trajectory trajectory;
  make_trajectory(samples, trajectory);
  std::vector<msg::TrajectoryPoint> points;
  for (const auto& q : samples) {
    points.push_back({q.s_m, q.t_s, q.x_m, q.y_m, q.yaw_rad, q.kappa_1_m, q.v_m_s, q.a_m_s2});
  }
  trajectory.points._buffer = points.data();
  trajectory.points._length = trajectory.points._maximum = static_cast<uint32_t>(points.size());
  trajectory.points._release = false;
  core::Writer<msg::Trajectory> plan(participant, "plan/trajectory", core::qos_profile("latched"),
                                     &clock);

  // Every NatNet datagram, stamped on arrival (loopback: when it left the server).
  const uint32_t group = *mocap::parse_ipv4(kGroup);
  const uint32_t lo = *mocap::parse_ipv4("127.0.0.1");
  mocap::UdpSocket sniffer = mocap::UdpSocket::bind({group, kDataPort}, true);
  sniffer.join_multicast(group, lo);
  mocap::DatagramReceiver receiver({sniffer.fd()}, [&clock] { return clock.now_ns(); }, [] {},
                                   1u << 20);
  receiver.start();

  // The DDS observers, on their own executor.
  core::Executor exec(participant, clock, 1);
  core::Strand& strand = exec.create_strand("bench");
  core::Reader<msg::MocapRigidBody> body_reader(
    participant, "mocap/rigid_body", core::qos_profile("sensor"), exec, strand,
    [&](const msg::MocapRigidBody& m, const dds_sample_info_t&) {
      if (m.id == 1) {
        std::lock_guard l(stamps.mutex);
        stamps.frame_of_stamp[m.header.stamp_ns] = static_cast<int32_t>(m.frame_number);
      }
    });
  core::Reader<msg::Pose2D> pose_reader(
    participant, "robot/pose", core::qos_profile("pose"), exec, strand,
    [&](const msg::Pose2D& p, const dds_sample_info_t&) {
      const int64_t now = clock.now_ns();
      std::lock_guard l(stamps.mutex);
      stamps.poses.push_back({now, p.header.stamp_ns});
    });
  core::Reader<msg::VelocityCommand> command_reader(
    participant, "control/cmd_vel", core::qos_profile("command"), exec, strand,
    [&](const msg::VelocityCommand& c, const dds_sample_info_t&) {
      // The follower stamps each command with the start of the tick that computed it, before
      // it read the pose: the latency below includes the follower's own work.
      const int64_t now = clock.now_ns();
      std::lock_guard l(stamps.mutex);
      stamps.ticks.push_back(c.header.stamp_ns);
      stamps.command_arrivals_ns.push_back(now);
    });
  exec.set_active(strand, true);
  std::thread observer([&] { exec.spin(); });

  core::ProcessSpec spec;
  spec.name = "chain";
  spec.domain_id = domain;
  spec.threads = threads;  // deploy/sim.yaml's host runs 3
  spec.clock_epoch_ns = epoch;
  const std::string ports = "command_port: " + std::to_string(kCommandPort) +
                            ", data_port: " + std::to_string(kDataPort) +
                            ", multicast_group: " + kGroup;
  spec.instances = {
    instance("sim_motive", "airpath_mocap::SimMotive",
             "{local_address: 127.0.0.1, transport: multicast, tracking_loss_rate_hz: 0, " + ports +
               "}"),
    instance("kobuki_driver", "airpath_kobuki::KobukiDriver", "{device: " + pty.slave_path() + "}"),
    instance("natnet_client", "airpath_mocap::NatnetClient",
             "{server_address: 127.0.0.1, local_address: 127.0.0.1, transport: multicast, " +
               ports + "}"),
    instance("pose_fusion", "airpath_mocap::PoseFusion", "{rigid_body_id: 1}"),
    instance("odometry_pose", "airpath_mocap::OdometryPose", "{}"),
    instance("path_follower", "airpath_control::PathFollower",
             controller.empty() ? "{}" : "{controller: " + controller + "}"),
  };
  core::Host host(spec, core::ComponentIndex());
  plan.write(trajectory);
  std::thread host_thread([&] { (void)host.run(seconds); });
  host_thread.join();
  exec.stop();
  observer.join();
  receiver.stop();

  std::vector<mocap::Datagram> datagrams;
  receiver.drain(datagrams);
  LatencyResult out;
  std::lock_guard l(stamps.mutex);
  for (const auto& d : datagrams) {
    mocap::natnet::MessageId id{};
    uint16_t bytes = 0;
    if (mocap::natnet::decode_header(d.bytes, id, bytes) ||
        id != mocap::natnet::MessageId::kFrameOfData ||
        d.bytes.size() < 8) {
      continue;
    }
    int32_t frame = 0;
    std::memcpy(&frame, d.bytes.data() + 4, sizeof(frame));  // first field of a frame (natnet.md)
    stamps.datagram_ns.try_emplace(frame, d.arrival_ns);
    ++out.datagrams;
  }
  // Late ticks. The follower's timer fires on a 20 ms grid of unknown phase and never early.
  // The offsets (mod 20 ms) are turned so that their most common 0.1 ms bin sits mid-period
  // (no wrap-around), and the grid is their 1st percentile: a stray write (the zero sent on
  // activation) cannot move it, and the ticks that ran on time define it.
  const auto& ticks = stamps.ticks;
  constexpr int64_t kPeriod = 20'000'000;
  constexpr int64_t kBin = 100'000;
  if (ticks.size() > 1) {
    std::vector<int64_t> offsets;
    std::vector<int> bins(kPeriod / kBin, 0);
    for (const int64_t t : ticks) {
      offsets.push_back(((t - ticks.front()) % kPeriod + kPeriod) % kPeriod);
      ++bins[static_cast<size_t>(offsets.back() / kBin)];
    }
    const int64_t mode =
      kBin * static_cast<int64_t>(std::max_element(bins.begin(), bins.end()) - bins.begin());
    for (int64_t& o : offsets) {
      o = ((o - mode + kPeriod / 2) % kPeriod + kPeriod) % kPeriod;
    }
    std::vector<int64_t> sorted = offsets;
    std::sort(sorted.begin(), sorted.end());
    const int64_t grid = sorted[sorted.size() / 100];
    for (const int64_t o : offsets) {
      const int64_t late = std::max<int64_t>(0, o - grid);
      out.late_1ms += late > 1'000'000 ? 1 : 0;
      out.late_5ms += late > 5'000'000 ? 1 : 0;
      out.tick_late_ms.push_back(1e-6 * static_cast<double>(late));
    }
  }
  out.ticks = ticks.size();
  // The pose a tick used: the newest that had arrived when it ran (this process's reader gets
  // robot/pose as the follower's does). Its stamp is a mocap exposure when fusion published it
  // on a mocap frame, an odometry time otherwise.
  const auto& bc = stamps.base_control_ns;
  const auto& poses = stamps.poses;
  for (size_t i = 0; i < ticks.size(); ++i) {
    out.tick_to_bus_ms.push_back(1e-6 *
                                 static_cast<double>(stamps.command_arrivals_ns[i] - ticks[i]));
  }
  for (const int64_t tick : ticks) {
    const auto after = std::upper_bound(
      poses.begin(), poses.end(), tick,
      [](int64_t t, const Stamps::Arrival& a) { return t < a.arrival_ns; });
    if (after == poses.begin()) {
      continue;
    }
    const Stamps::Arrival& used = *std::prev(after);
    const auto frame = stamps.frame_of_stamp.find(used.stamp_ns);
    if (frame == stamps.frame_of_stamp.end()) {
      ++out.from_odometry;
      continue;
    }
    const auto left = stamps.datagram_ns.find(frame->second);
    const auto bytes_at = std::lower_bound(bc.begin(), bc.end(), tick);
    if (left == stamps.datagram_ns.end() || bytes_at == bc.end()) {
      continue;
    }
    const double a = 1e-6 * static_cast<double>(used.arrival_ns - left->second);
    const double b = 1e-6 * static_cast<double>(*bytes_at - tick);
    out.mocap_to_pose_ms.push_back(a);
    out.tick_to_bytes_ms.push_back(b);
    out.chain_ms.push_back(a + b);
    out.with_wait_ms.push_back(1e-6 * static_cast<double>(*bytes_at - left->second));
  }
  return out;
}

struct Cost {
  int exit_code = -1;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  double max_rss_mib = 0.0;
};

/// `airpath --domain D run DEPLOY --process sim --record DIR` to completion, with its rusage.
Cost run_cost(const std::string& airpath, const std::string& deploy, dds_domainid_t domain,
              const std::string& record) {
  Cost out;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string d = std::to_string(domain);
    execlp(airpath.c_str(), airpath.c_str(), "--domain", d.c_str(), "run", deploy.c_str(),
           "--process", "sim", "--record", record.c_str(), "--duration", "150",
           static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid) {
    return out;
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  out.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  out.max_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is KiB
  return out;
}

void print_row(const char* name, const std::vector<double>& v) {
  std::printf("  %-44s %8.3f %8.3f %8.3f  (%zu)\n", name, percentile(v, 0.5), percentile(v, 0.99),
              v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()), v.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_chain: NatNet datagram -> Kobuki command bytes latency, and the cost of "
               "the deploy/sim.yaml host"};
  double seconds = 20.0;
  std::string deploy;
  int domain = 97;
  app.add_option("--seconds", seconds, "length of the latency run, s")->capture_default_str();
  app.add_option("--deploy", deploy, "deploy/sim.yaml, for the cost run (empty: skip it)");
  app.add_option("--domain", domain, "DDS domain of the latency run")->capture_default_str();
  size_t threads = 3;
  app.add_option("--threads", threads, "executor threads of the chain's host (sim.yaml: 3)")
    ->capture_default_str();
  std::string controller;
  app.add_option("--controller", controller, "follower controller (empty: its default)");
  std::string airpath = "airpath";
  app.add_option("--airpath", airpath, "the airpath executable, for the cost run")
    ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::printf("bench_chain: %.0f s of the mocap -> command chain on loopback\n\n", seconds);
  const LatencyResult r = run_latency(seconds, domain, controller, threads);
  std::printf("latency, ms                                      median      p99      max  (n)\n");
  print_row("datagram left -> pose available", r.mocap_to_pose_ms);
  print_row("control tick -> command bytes on the pty", r.tick_to_bytes_ms);
  print_row("  of which: tick -> command at a DDS reader", r.tick_to_bus_ms);
  print_row("chain, excluding the wait for the tick", r.chain_ms);
  print_row("datagram left -> command bytes (with wait)", r.with_wait_ms);
  print_row("control tick after its grid time", r.tick_late_ms);
  std::printf("\nNatNet datagrams seen: %zu; control ticks: %zu (%zu used an odometry update)\n",
              r.datagrams, r.ticks, r.from_odometry);
  const double ticks = std::max<double>(1.0, static_cast<double>(r.ticks));
  std::printf("late control ticks: %.2f %% more than 1 ms after the grid, %.2f %% more than 5 ms\n",
              100.0 * static_cast<double>(r.late_1ms) / ticks,
              100.0 * static_cast<double>(r.late_5ms) / ticks);
  const double p99 = percentile(r.chain_ms, 0.99);
  const bool pass = r.chain_ms.size() >= 50 && p99 <= 1.0;
  std::printf("target chain p99 <= 1 ms: %s (p99 %.3f ms over %zu samples)\n",
              pass ? "PASS" : "FAIL", p99, r.chain_ms.size());

  if (!deploy.empty()) {
    const auto record = std::filesystem::temp_directory_path() /
                        ("bench_chain_" + std::to_string(::getpid()));
    const Cost c = run_cost(airpath, deploy, domain + 1, record.string());
    std::printf("\n%s host (one process, a whole run): exit %d, wall %.1f s, CPU %.1f s = %.0f %% "
                "of one core, peak RSS %.0f MiB\n",
                deploy.c_str(), c.exit_code, c.wall_s, c.cpu_s,
                c.wall_s > 0 ? 100.0 * c.cpu_s / c.wall_s : 0.0, c.max_rss_mib);
    std::error_code ec;
    std::filesystem::remove_all(record, ec);
  }
  return 0;
}
