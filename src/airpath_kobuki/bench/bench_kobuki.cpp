// Copyright 2026 airpath developers. Apache-2.0.
// bench_kobuki: (1) packets per second the finder frames and decodes on a stream with 10 %
// garbage, side by side with a clean stream and with byte-by-byte feeding; (2) the time from
// a VelocityCommand sample being written on the bus to its bytes appearing on the pty master,
// with the driver sending fresh commands at once and with it waiting for the next feedback
// packet (kobuki_core's way). Prints tables of ratios measured in one run; no pass/fail on
// timing. --quick makes a short smoke run.
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "airpath_core/endpoint.hpp"
#include "airpath_core/host.hpp"
#include "airpath_core/testing.hpp"
#include "airpath_kobuki/protocol_core.hpp"
#include "airpath_kobuki/serial_port.hpp"
#include "airpath_kobuki/sim_core.hpp"

using namespace airpath;          // NOLINT
using namespace airpath::kobuki;  // NOLINT
using SteadyClock = std::chrono::steady_clock;

namespace {

// ---- (1) finder throughput ----

std::vector<std::vector<uint8_t>> realistic_packets(size_t n) {
  SimKobukiCore::Config c;
  SimKobukiCore sim(c, 0);
  std::vector<std::vector<uint8_t>> out;
  out.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    const int64_t t = static_cast<int64_t>(k) * 20'000'000;
    sim.receive(encode_command(base_control_from_velocity(0.3, k % 500 < 250 ? 0.4 : -0.4)), t);
    out.push_back(sim.step(t + 20'000'000));
  }
  return out;
}

std::vector<uint8_t> stream_of(const std::vector<std::vector<uint8_t>>& packets,
                               double garbage_fraction, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> s;
  double owed = 0.0;
  for (const auto& p : packets) {
    // Garbage bytes (any value, false headers included) so that they make up the fraction.
    owed += garbage_fraction / (1.0 - garbage_fraction) * static_cast<double>(p.size());
    const size_t n = owed > 0.0 ? rng() % (2 * static_cast<size_t>(owed) + 1) : 0;
    owed -= static_cast<double>(n);
    for (size_t i = 0; i < n; ++i) s.push_back(static_cast<uint8_t>(rng()));
    s.insert(s.end(), p.begin(), p.end());
  }
  return s;
}

struct FinderRun {
  double packets_per_s = 0.0;
  uint64_t packets = 0;
  ErrorCounts counts;
};

FinderRun run_finder(const std::vector<uint8_t>& stream, size_t chunk, int repeats) {
  FinderRun best;
  for (int r = 0; r < repeats; ++r) {
    PacketFinder finder;
    uint64_t decoded = 0;
    uint64_t checksum = 0;  // keeps the decode from being optimised away
    const auto t0 = SteadyClock::now();
    for (size_t pos = 0; pos < stream.size(); pos += chunk) {
      const size_t n = std::min(chunk, stream.size() - pos);
      finder.feed(std::span<const uint8_t>(stream.data() + pos, n),
                  [&](std::span<const uint8_t> payload) {
                    Feedback f;
                    decode_feedback(payload, f, finder.counts());
                    if (f.basic) checksum += f.basic->left_encoder;
                    ++decoded;
                  });
    }
    const double s = std::chrono::duration<double>(SteadyClock::now() - t0).count();
    const double rate = static_cast<double>(decoded) / s;
    if (rate > best.packets_per_s) {
      best = {rate, decoded, finder.counts()};
    }
    if (checksum == 42) std::printf(" ");
  }
  return best;
}

// ---- (2) command latency through the driver ----

/// The robot end of the pty: streams feedback every 20 ms, answers the version request, and
/// stamps the arrival of every BaseControl.
class BenchRobot {
 public:
  explicit BenchRobot(const Pty& pty) : fd_(pty.master_fd()) {
    thread_ = std::thread([this] { run(); });
  }
  ~BenchRobot() {
    stop_ = true;
    thread_.join();
  }
  /// Called by the publisher just before it writes the sample commanding 'speed'.
  void expect(int16_t speed, SteadyClock::time_point sent) {
    std::lock_guard l(mutex_);
    sent_[speed] = sent;
  }
  std::vector<double> take_latencies_ms() {
    std::lock_guard l(mutex_);
    sent_.clear();
    return std::exchange(latencies_ms_, {});
  }
  /// Waits until the driver has sent 'n' base-control commands; false at 'deadline'.
  bool wait_for_base_controls(uint64_t n, SteadyClock::time_point deadline) {
    std::unique_lock l(mutex_);
    return changed_.wait_until(l, deadline, [&] { return base_controls_ >= n; });
  }
  /// Waits until 'n' expected commands have arrived (or 'deadline'); returns how many did.
  size_t wait_for_latencies(size_t n, SteadyClock::time_point deadline) {
    std::unique_lock l(mutex_);
    changed_.wait_until(l, deadline, [&] { return latencies_ms_.size() >= n; });
    return latencies_ms_.size();
  }

 private:
  void run() {
    PacketFinder finder;
    std::vector<Command> cmds;
    std::vector<uint8_t> buf(512);
    bool answer = false;
    uint16_t stamp = 0;
    auto next = SteadyClock::now();
    while (!stop_) {
      const auto now = SteadyClock::now();
      if (now >= next) {
        Feedback f;
        BasicSensorData b;
        b.timestamp_ms = stamp;
        stamp = static_cast<uint16_t>(stamp + 20);
        f.basic = b;
        f.inertial = Inertial{};
        if (answer) {
          f.hardware_version = Version{1, 0, 4, false};
          f.firmware_version = Version{1, 2, 0, false};
          f.unique_id = UniqueId{1, 2, 3};
          answer = false;
        }
        (void)write_bytes(fd_, encode_feedback(f));
        next += std::chrono::milliseconds(20);
        continue;
      }
      pollfd p{fd_, POLLIN, 0};
      const int wait_ms = static_cast<int>(
        std::chrono::duration_cast<std::chrono::milliseconds>(next - now).count()) + 1;
      if (::poll(&p, 1, wait_ms) <= 0 || (p.revents & POLLIN) == 0) continue;
      const ssize_t n = ::read(fd_, buf.data(), buf.size());
      const auto arrival = SteadyClock::now();
      if (n <= 0) continue;
      finder.feed(std::span<const uint8_t>(buf.data(), static_cast<size_t>(n)),
                  [&](std::span<const uint8_t> payload) {
                    cmds.clear();
                    decode_commands(payload, cmds, finder.counts());
                    for (const Command& c : cmds) {
                      if (std::holds_alternative<RequestExtra>(c)) answer = true;
                      if (const auto* bc = std::get_if<BaseControl>(&c)) {
                        arrived(bc->speed_mm_s, arrival);
                      }
                    }
                  });
    }
  }
  void arrived(int16_t speed, SteadyClock::time_point at) {
    std::lock_guard l(mutex_);
    ++base_controls_;
    changed_.notify_all();
    const auto it = sent_.find(speed);
    if (it != sent_.end()) {
      latencies_ms_.push_back(std::chrono::duration<double, std::milli>(at - it->second).count());
      sent_.erase(it);  // the driver repeats it after every packet: the first arrival counts
    }
  }

  int fd_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable changed_;  // a base control arrived
  uint64_t base_controls_ = 0;
  std::map<int16_t, SteadyClock::time_point> sent_;
  std::vector<double> latencies_ms_;
  std::thread thread_;
};

/// Waits on a status condition until 'writer' matches a reader; false at 'deadline'.
bool wait_matched(const core::Participant& participant, core::WriterBase& writer,
                  SteadyClock::time_point deadline) {
  core::check(dds_set_status_mask(writer.get(), DDS_PUBLICATION_MATCHED_STATUS),
              "dds_set_status_mask");
  core::WaitSet waitset(participant);
  waitset.attach(writer.get(), 1);
  // matched_readers() reads (and so resets) the status, which clears the condition.
  while (writer.matched_readers() == 0) {
    const auto left = deadline - SteadyClock::now();
    if (left <= std::chrono::nanoseconds::zero()) {
      return false;
    }
    dds_attach_t triggered = 0;
    (void)waitset.wait(&triggered, 1,
                       std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
  }
  return true;
}

struct LatencyRun {
  size_t samples = 0;
  size_t sent = 0;
  double median_ms = 0.0;
  double p99_ms = 0.0;
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

LatencyRun run_latency(bool send_on_command, int samples, dds_domainid_t domain) {
  Pty pty;
  BenchRobot robot(pty);
  core::ProcessSpec spec;
  spec.name = "bench";
  spec.domain_id = domain;
  // No ramps, so the bytes carry exactly the commanded speed.
  spec.instances.push_back(
    {"kobuki_driver", "airpath_kobuki::KobukiDriver",
     YAML::Load("{device: " + pty.slave_path() + ", send_on_command: " +
                (send_on_command ? "true" : "false") +
                ", linear_accel_m_s2: 0, linear_decel_m_s2: 0, angular_accel_rad_s2: 0, "
                "angular_decel_rad_s2: 0, cmd_timeout_s: 1.0}"),
     {}, {}, 1});
  core::Host host(spec, core::ComponentIndex());
  std::thread host_thread([&] {
    host.run(0.0);
  });

  core::Participant participant(domain);
  core::Clock clock;
  core::Writer<msg::VelocityCommand> writer(participant, "control/cmd_vel",
                                            core::qos_profile("command"), &clock);
  // Ready when the driver streams commands (versions checked) and our writer is matched.
  const auto give_up = SteadyClock::now() + std::chrono::seconds(10);
  (void)robot.wait_for_base_controls(5, give_up);
  (void)wait_matched(participant, writer, give_up);
  std::mt19937 rng(1);
  LatencyRun out;
  for (int k = 0; k < samples; ++k) {
    // Random phase against the 50 Hz stream: 23..37 ms apart.
    std::this_thread::sleep_for(std::chrono::milliseconds(23 + rng() % 15));
    const auto speed = static_cast<int16_t>(1 + k % 300);
    msg::VelocityCommand m{};
    m.header.frame_id = const_cast<char*>("base_link");
    m.v_m_s = speed / 1000.0 + 0.0004;  // truncates to exactly 'speed' mm/s
    robot.expect(speed, SteadyClock::now());
    writer.write(m);
    ++out.sent;
  }
  // The last commands are still on their way: wait for them (bounded).
  (void)robot.wait_for_latencies(static_cast<size_t>(out.sent),
                                 SteadyClock::now() + std::chrono::seconds(1));
  const std::vector<double> lat = robot.take_latencies_ms();
  // Host::stop() also takes effect when it comes before the host's executor exists.
  host.stop(0);
  host_thread.join();
  out.samples = lat.size();
  if (!lat.empty()) {
    out.median_ms = percentile(lat, 0.5);
    out.p99_ms = percentile(lat, 0.99);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const size_t n_packets = quick ? 2000 : 50000;
  const int repeats = quick ? 1 : 5;
  const int samples = quick ? 40 : 300;
  std::printf("bench_kobuki%s: Kobuki protocol finder and driver command latency\n\n",
              quick ? " --quick (smoke run, numbers not meaningful)" : "");

  const auto packets = realistic_packets(n_packets);
  const auto clean = stream_of(packets, 0.0, 1);
  const auto dirty = stream_of(packets, 0.10, 2);
  const FinderRun chunked = run_finder(dirty, 64, repeats);
  const FinderRun clean_run = run_finder(clean, 64, repeats);
  const FinderRun bytewise = run_finder(dirty, 1, repeats);
  const double garbage = 1.0 - static_cast<double>(clean.size()) / static_cast<double>(dirty.size());
  std::printf("finder, 10 %% garbage (%.1f %% of %zu bytes, random values), %zu feedback packets:\n",
              100.0 * garbage, dirty.size(), packets.size());
  std::printf("  %-38s %12s %10s %12s\n", "feed", "packets/s", "found", "x real time");
  auto row = [&](const char* name, const FinderRun& r) {
    std::printf("  %-38s %12.0f %9.2f%% %12.0f\n", name, r.packets_per_s,
                100.0 * static_cast<double>(r.packets) / static_cast<double>(packets.size()),
                r.packets_per_s / 50.0);
  };
  row("10 % garbage, 64-byte chunks", chunked);
  row("10 % garbage, byte by byte", bytewise);
  row("clean stream, 64-byte chunks", clean_run);
  std::printf("  ratios: garbage/clean %.2f, byte-by-byte/chunks %.2f; errors with garbage: %llu "
              "checksum, %llu discarded bytes\n\n",
              chunked.packets_per_s / clean_run.packets_per_s,
              bytewise.packets_per_s / chunked.packets_per_s,
              static_cast<unsigned long long>(chunked.counts.checksum_errors),
              static_cast<unsigned long long>(chunked.counts.discarded_bytes));

  const auto domain = airpath::core::testing::test_domain();
  const LatencyRun fast = run_latency(true, samples, domain);
  const LatencyRun paced = run_latency(false, samples, domain);
  std::printf("command latency, VelocityCommand write -> its bytes on the pty master:\n");
  std::printf("  %-42s %8s %10s %10s\n", "driver", "samples", "median ms", "p99 ms");
  std::printf("  %-42s %4zu/%-3zu %10.3f %10.3f\n", "send_on_command: true (default)", fast.samples,
              fast.sent, fast.median_ms, fast.p99_ms);
  std::printf("  %-42s %4zu/%-3zu %10.3f %10.3f\n", "send_on_command: false (after next packet)",
              paced.samples, paced.sent, paced.median_ms, paced.p99_ms);
  if (fast.median_ms > 0.0 && fast.p99_ms > 0.0) {
    std::printf("  ratio false/true: median %.1f, p99 %.1f\n", paced.median_ms / fast.median_ms,
                paced.p99_ms / fast.p99_ms);
  }
  const bool ok = chunked.packets > 0 && fast.samples * 2 >= fast.sent &&
                  paced.samples * 2 >= paced.sent;
  if (!ok) {
    std::fprintf(stderr, "bench_kobuki: a measurement collected too few samples\n");
  }
  return ok ? 0 : 1;
}
