// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_BENCH__OURS_HOP_HPP_
#define AIRPATH_BENCH__OURS_HOP_HPP_

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "airpath_core/endpoint.hpp"
#include "airpath_core/executor.hpp"
#include "hop.hpp"

namespace airpath::bench {

/// Case (b): the pinger on airpath_core. A single-threaded Executor spins on its own thread; the
/// Reader<Chatter> callback records the pong and writes the next ping through Writer<Chatter>.
/// The calling thread only starts a round and waits for its end.
class OursPinger final : public Pinger {
 public:
  OursPinger(dds_domainid_t domain, const HopTopics& topics);
  /// Stops the executor and joins its thread.
  ~OursPinger() override;

  bool wait_matched(SteadyTime deadline) override;
  bool run(size_t count, SteadyTime deadline, std::vector<int64_t>* rtt_ns) override;

 private:
  void on_pong(const msg::Chatter& pong);

  core::Participant participant_;
  core::Clock clock_;
  core::Executor executor_;
  core::Strand& strand_;
  std::mutex mutex_;
  std::condition_variable changed_;
  // Guarded by mutex_.
  bool writer_matched_ = false;
  bool reader_matched_ = false;
  size_t remaining_ = 0;        // round trips left in the current round (0: idle)
  uint64_t seq_ = 0;            // number of the ping in flight
  std::vector<int64_t>* rtt_ns_ = nullptr;
  std::string error_;
  // Declared after the executor and the state their callbacks use, so they go first.
  core::Writer<msg::Chatter> writer_;
  core::Reader<msg::Chatter> reader_;
  std::thread spin_thread_;
};

/// Case (b), far end: a Host runs one airpath_bench::Pong component, found through the
/// component index, on a single-threaded executor until SIGTERM or SIGINT. Returns the host's
/// exit code.
int run_ours_pong(dds_domainid_t domain, const HopTopics& topics);

}  // namespace airpath::bench

#endif  // AIRPATH_BENCH__OURS_HOP_HPP_
