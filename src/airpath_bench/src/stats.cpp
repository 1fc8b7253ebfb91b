// Copyright 2026 airpath developers. Apache-2.0.
#include "stats.hpp"

#include <algorithm>
#include <stdexcept>

namespace airpath::bench {

int64_t percentile(const std::vector<int64_t>& sorted, int percent) {
  if (sorted.empty() || percent < 1 || percent > 100) {
    throw std::invalid_argument("percentile: empty samples or percent outside 1..100");
  }
  // rank = ceil(percent * n / 100), in integers so that 99 % of 100 is exactly rank 99.
  const size_t n = sorted.size();
  const size_t rank = (static_cast<size_t>(percent) * n + 99) / 100;
  return sorted[std::max<size_t>(rank, 1) - 1];
}

LatencySummary summarize_one_way(std::vector<int64_t> rtt_ns) {
  LatencySummary s;
  s.samples = rtt_ns.size();
  if (rtt_ns.empty()) {
    return s;
  }
  std::sort(rtt_ns.begin(), rtt_ns.end());
  // One way = RTT / 2; ns -> µs.
  const auto one_way_us = [](int64_t rtt) { return static_cast<double>(rtt) / 2000.0; };
  s.median_us = one_way_us(percentile(rtt_ns, 50));
  s.p90_us = one_way_us(percentile(rtt_ns, 90));
  s.p99_us = one_way_us(percentile(rtt_ns, 99));
  s.max_us = one_way_us(rtt_ns.back());
  return s;
}

}  // namespace airpath::bench
