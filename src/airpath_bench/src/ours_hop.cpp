// Copyright 2026 airpath developers. Apache-2.0.
#include "ours_hop.hpp"

#include <cstdlib>
#include <stdexcept>

#include "airpath_core/host.hpp"

namespace airpath::bench {
namespace {

// The profile both ends use; raw_hop.cpp sets the same policies by hand.
constexpr const char* kProfile = "command";

}  // namespace

OursPinger::OursPinger(dds_domainid_t domain, const HopTopics& topics)
: participant_(domain),
  executor_(participant_, clock_, 1),
  strand_(executor_.create_strand("pinger")),
  writer_(participant_, topics.ping, core::qos_profile(kProfile), &clock_),
  reader_(participant_, topics.pong, core::qos_profile(kProfile), executor_, strand_,
          [this](const msg::Chatter& m, const dds_sample_info_t&) { on_pong(m); }) {
  // Bound before the ponger exists, so no match can happen unobserved.
  writer_.on_publication_matched(executor_, strand_, [this](const auto& st) {
    const std::lock_guard lock(mutex_);
    writer_matched_ = st.current_count > 0;
    changed_.notify_all();
  });
  reader_.on_subscription_matched(executor_, strand_, [this](const auto& st) {
    const std::lock_guard lock(mutex_);
    reader_matched_ = st.current_count > 0;
    changed_.notify_all();
  });
  executor_.set_error_handler(strand_, [this](const std::exception& e) {
    const std::lock_guard lock(mutex_);
    error_ = e.what();
    changed_.notify_all();
  });
  executor_.set_active(strand_, true);
  spin_thread_ = std::thread([this] {
    try {
      executor_.spin();
    } catch (const std::exception& e) {
      const std::lock_guard lock(mutex_);
      error_ = std::string("executor: ") + e.what();
      changed_.notify_all();
    }
  });
}

OursPinger::~OursPinger() {
  executor_.stop();
  spin_thread_.join();
}

bool OursPinger::wait_matched(SteadyTime deadline) {
  std::unique_lock lock(mutex_);
  changed_.wait_until(lock, deadline, [this] {
    return (writer_matched_ && reader_matched_) || !error_.empty();
  });
  if (!error_.empty()) {
    throw std::runtime_error(error_);
  }
  return writer_matched_ && reader_matched_;
}

bool OursPinger::run(size_t count, SteadyTime deadline, std::vector<int64_t>* rtt_ns) {
  if (count == 0) {
    return true;
  }
  uint64_t seq = 0;
  {
    const std::lock_guard lock(mutex_);
    remaining_ = count;
    rtt_ns_ = rtt_ns;
    seq = ++seq_;
  }
  writer_.write(make_ping(seq, steady_ns()));
  std::unique_lock lock(mutex_);
  const bool done = changed_.wait_until(lock, deadline, [this] {
    return remaining_ == 0 || !error_.empty();
  });
  if (!error_.empty()) {
    throw std::runtime_error(error_);
  }
  if (!done) {
    // Late pongs of this round are ignored from now on.
    remaining_ = 0;
    rtt_ns_ = nullptr;
  }
  return done;
}

void OursPinger::on_pong(const msg::Chatter& pong) {
  const int64_t now = steady_ns();
  // Uncontended: the thread in run() waits on the condition variable meanwhile.
  const std::lock_guard lock(mutex_);
  if (remaining_ == 0 || pong.seq != seq_) {
    return;
  }
  if (rtt_ns_ != nullptr) {
    rtt_ns_->push_back(now - pong.sent_ns);
  }
  if (--remaining_ == 0) {
    changed_.notify_all();
    return;
  }
  writer_.write(make_ping(++seq_, steady_ns()));
}

int run_ours_pong(dds_domainid_t domain, const HopTopics& topics) {
  // The pinger prints the results; the host's start and stop lines would only clutter them.
  (void)setenv("AIRPATH_LOG_LEVEL", "warn", /*overwrite=*/0);
  core::ProcessSpec spec;
  spec.name = "bench_hop_pong";
  spec.threads = 1;
  spec.domain_id = domain;
  core::InstanceSpec pong;
  pong.name = "pong";
  pong.type = "airpath_bench::Pong";
  pong.remap = {{"ping", topics.ping}, {"pong", topics.pong}};
  spec.instances.push_back(std::move(pong));
  core::Host host(std::move(spec), core::ComponentIndex());
  return host.run();
}

}  // namespace airpath::bench
