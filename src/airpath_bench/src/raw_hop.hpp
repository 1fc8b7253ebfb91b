// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_BENCH__RAW_HOP_HPP_
#define AIRPATH_BENCH__RAW_HOP_HPP_

#include <dds/dds.h>

#include "airpath_core/entity.hpp"
#include "hop.hpp"

namespace airpath::bench {

/// Case (a): the pinger on the plain Cyclone C API. One thread writes a ping, blocks in
/// dds_waitset_wait on a read condition, takes the pong with a loan and writes the next ping.
///
/// airpath_core::Entity only deletes the handles; no airpath code runs per sample.
class RawPinger final : public Pinger {
 public:
  RawPinger(dds_domainid_t domain, const HopTopics& topics);

  bool wait_matched(SteadyTime deadline) override;
  bool run(size_t count, SteadyTime deadline, std::vector<int64_t>* rtt_ns) override;

 private:
  core::Entity participant_;
  core::Entity ping_topic_;
  core::Entity pong_topic_;
  core::Entity writer_;
  core::Entity reader_;
  core::Entity read_condition_;
  core::Entity data_waitset_;
  core::Entity match_waitset_;
  uint64_t seq_ = 0;
};

/// Case (a), far end: echoes every ping on 'topics.pong', on the plain Cyclone C API, until
/// SIGTERM or SIGINT. Returns the process exit code.
int run_raw_pong(dds_domainid_t domain, const HopTopics& topics);

}  // namespace airpath::bench

#endif  // AIRPATH_BENCH__RAW_HOP_HPP_
