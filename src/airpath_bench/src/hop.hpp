// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_BENCH__HOP_HPP_
#define AIRPATH_BENCH__HOP_HPP_

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "airpath_msgs/msgs.hpp"

namespace airpath::bench {

using SteadyTime = std::chrono::steady_clock::time_point;

/// Bus names of one case; each case also runs on a domain of its own.
struct HopTopics {
  std::string ping;
  std::string pong;
};

/// Topics of case 'name' ("raw", "ours") for the pinger process 'pinger_pid'.
inline HopTopics hop_topics(const std::string& name, int64_t pinger_pid) {
  const std::string base = "bench_hop_" + std::to_string(pinger_pid) + "_" + name;
  return {base + "_ping", base + "_pong"};
}

/// The payload: short, as ddsperf's 12-byte KS type.
inline constexpr const char* kPingText = "hop";

/// Monotonic time, ns; both ends of a round trip are read in the pinger process.
inline int64_t steady_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
    std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Ping number 'seq', stamped with the monotonic time 'sent_ns' at which it is written.
inline msg::Chatter make_ping(uint64_t seq, int64_t sent_ns) {
  msg::Chatter m{};
  m.header.frame_id = const_cast<char*>("");
  m.seq = seq;
  m.sent_ns = sent_ns;
  m.text = const_cast<char*>(kPingText);
  return m;
}

/// The pinger end of one case, in the pinger process.
///
/// Both implementations run one round trip at a time: write ping n, wait for pong n, write ping
/// n + 1. A pong with another number (the answer to a handshake ping that timed out) is ignored.
class Pinger {
 public:
  Pinger() = default;
  Pinger(const Pinger&) = delete;
  Pinger& operator=(const Pinger&) = delete;
  virtual ~Pinger() = default;

  /// Blocks until the ping writer has matched a reader and the pong reader a writer, or until
  /// 'deadline'; returns whether both matched.
  virtual bool wait_matched(SteadyTime deadline) = 0;

  /// Runs 'count' round trips and appends each round-trip time (ns) to 'rtt_ns' when it is not
  /// null; returns false if they were not all done by 'deadline'.
  virtual bool run(size_t count, SteadyTime deadline, std::vector<int64_t>* rtt_ns) = 0;
};

}  // namespace airpath::bench

#endif  // AIRPATH_BENCH__HOP_HPP_
