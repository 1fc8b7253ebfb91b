// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_BENCH__STATS_HPP_
#define AIRPATH_BENCH__STATS_HPP_

#include <cstddef>
#include <cstdint>
#include <vector>

namespace airpath::bench {

/// One-way latency figures of one case, µs.
struct LatencySummary {
  size_t samples = 0;
  double median_us = 0.0;
  double p90_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

/// The nearest-rank 'percent' percentile of ascending 'sorted': the smallest value with at least
/// percent % of the values at or below it. 'sorted' must not be empty; 1 <= 'percent' <= 100.
int64_t percentile(const std::vector<int64_t>& sorted, int percent);

/// Summarises round-trip times 'rtt_ns' as one-way latencies, RTT / 2 (as ddsperf reports).
LatencySummary summarize_one_way(std::vector<int64_t> rtt_ns);

}  // namespace airpath::bench

#endif  // AIRPATH_BENCH__STATS_HPP_
