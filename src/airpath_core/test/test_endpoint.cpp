// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "airpath_core/endpoint.hpp"
#include "airpath_core/testing.hpp"

using airpath::core::Clock;
using airpath::core::Executor;
using airpath::core::Participant;
using airpath::core::QosSpec;
using airpath::core::Reader;
using airpath::core::Writer;
using airpath::msg::Chatter;

namespace {

using airpath::core::testing::test_domain;

std::string unique_topic(const char* base) { return std::string(base) + "_" + std::to_string(getpid()); }

Chatter chatter(uint64_t seq) {
  Chatter m{};
  m.header.frame_id = const_cast<char*>("test");
  m.seq = seq;
  m.text = const_cast<char*>("x");
  return m;
}

}  // namespace

// 360 Hz writer, reader with a 20 ms time-based filter: Cyclone 0.10.2 alone delivers all
// 360; our reader must keep 40-50 per second, none closer than 20 ms by source time stamp
// (2.78 ms spacing: every 8th sample, 22.2 ms apart, 45 per second).
TEST(Endpoint, time_based_filter_is_enforced_per_instance_by_source_timestamp) {
  const Participant participant(test_domain());
  const Clock clock;
  Executor exec(participant, clock, 2);
  auto& wstrand = exec.create_strand("writer");
  auto& rstrand = exec.create_strand("reader");
  const std::string topic = unique_topic("tbf");
  QosSpec rq = airpath::core::qos_profile("sensor");
  rq.history = airpath::core::History::kKeepAll;
  rq.time_based_filter_s = 0.020;
  std::vector<dds_time_t> stamps;
  Reader<Chatter> reader(participant, topic, rq, exec, rstrand,
                         [&](const Chatter&, const dds_sample_info_t& info) {
                           stamps.push_back(info.source_timestamp);
                         });
  QosSpec all = airpath::core::qos_profile("sensor");
  all.history = airpath::core::History::kKeepAll;
  Reader<Chatter> unfiltered(participant, topic, all);
  Writer<Chatter> writer(participant, topic, airpath::core::qos_profile("sensor"), &clock);
  uint64_t seq = 0;
  const int64_t period_ns = 1'000'000'000 / 360;
  const int64_t t0 = clock.now_ns();
  auto tick = exec.add_timer(wstrand, period_ns, [&] {
    // Stamped on the ideal 360 Hz grid: the filter works on source time stamps, and a tick the
    // loaded machine skipped must not make this a test of the scheduler.
    ++seq;
    writer.write(chatter(seq), t0 + static_cast<int64_t>(seq) * period_ns);
    if (seq == 360) exec.stop();
  });
  exec.set_active(rstrand, true);
  exec.set_active(wstrand, true);
  exec.spin();
  ASSERT_EQ(seq, 360u);
  // The reader's strand may not have run for the last accepted sample before spin() returned.
  reader.take([&](const Chatter&, const dds_sample_info_t& info) {
    stamps.push_back(info.source_timestamp);
  });
  const double span_s = static_cast<double>(stamps.back() - stamps.front()) * 1e-9;
  const double per_second = static_cast<double>(stamps.size() - 1) / span_s;
  EXPECT_GE(per_second, 40.0);
  EXPECT_LE(per_second, 50.0);
  for (size_t i = 1; i < stamps.size(); ++i) {
    EXPECT_GE(stamps[i] - stamps[i - 1], 20'000'000) << "samples " << i - 1 << " and " << i;
  }
  EXPECT_EQ(reader.filtered_out() + stamps.size(), 360u);
  // A reader on its own topic entity without a filter is unaffected: it got up to its depth.
  EXPECT_EQ(unfiltered.take([](const Chatter&, const dds_sample_info_t&) {}), 360u);
}

// A keep-last-1 reader read at its own 50 Hz timer always holds the freshest sample: the last
// one written (so never older than one writer period), one sample only, no queue.
TEST(Endpoint, keep_last_one_read_at_own_rate_holds_the_freshest_sample) {
  const Participant participant(test_domain());
  const Clock clock;
  Executor exec(participant, clock, 2);
  auto& wstrand = exec.create_strand("writer");
  auto& rstrand = exec.create_strand("reader");
  const std::string topic = unique_topic("kl1");
  Reader<Chatter> reader(participant, topic, airpath::core::qos_profile("sensor"));
  Writer<Chatter> writer(participant, topic, airpath::core::qos_profile("sensor"), &clock);
  const int64_t writer_period_ns = 1'000'000'000 / 360;
  uint64_t seq = 0;
  std::atomic<uint64_t> last_written{0};
  std::vector<size_t> held;
  size_t stale = 0;
  auto wtick = exec.add_timer(wstrand, writer_period_ns, [&] {
    writer.write(chatter(++seq));
    last_written.store(seq);
  });
  auto rtick = exec.add_timer(rstrand, 20'000'000, [&] {
    // Local delivery is synchronous in dds_write, so every write completed before this read is
    // in the reader cache.
    const uint64_t newest = last_written.load();
    held.push_back(reader.read([&](const Chatter& m, const dds_sample_info_t&) {
      if (m.seq < newest) ++stale;
    }));
    if (held.size() == 60) exec.stop();
  });
  exec.set_active(wstrand, true);
  exec.set_active(rstrand, true);
  exec.spin();
  ASSERT_EQ(held.size(), 60u);
  // The first ticks may come before the writer's first sample.
  const size_t with_data = static_cast<size_t>(std::count(held.begin(), held.end(), 1u));
  EXPECT_GE(with_data, 55u);
  EXPECT_EQ(std::count_if(held.begin(), held.end(), [](size_t n) { return n > 1; }), 0);
  EXPECT_EQ(stale, 0u) << "a read returned a sample older than the last one written";
}

TEST(Endpoint, deadline_and_liveliness_events_fire_when_the_writer_stops) {
  const Participant participant(test_domain());
  const Clock clock;
  Executor exec(participant, clock, 1);
  auto& strand = exec.create_strand("test");
  const std::string topic = unique_topic("evt");
  QosSpec q = airpath::core::qos_profile("sensor");
  q.deadline_s = 0.05;
  q.liveliness = airpath::core::Liveliness::kManualByTopic;
  // Longer than the deadline: once liveliness is lost the instance has no live writer and
  // Cyclone stops checking its deadline.
  q.liveliness_lease_s = 0.2;
  Reader<Chatter> reader(participant, topic, q, exec, strand,
                         [](const Chatter&, const dds_sample_info_t&) {});
  Writer<Chatter> writer(participant, topic, q, &clock);
  int64_t stopped_ns = 0;
  int64_t deadline_ns = 0;
  int64_t not_alive_ns = 0;
  uint64_t seq = 0;
  auto finish = [&] {
    if (deadline_ns != 0 && not_alive_ns != 0) exec.stop();
  };
  reader.on_deadline_missed(exec, strand, [&](const dds_requested_deadline_missed_status_t&) {
    if (stopped_ns != 0 && deadline_ns == 0) deadline_ns = clock.now_ns();
    finish();
  });
  reader.on_liveliness_changed(exec, strand, [&](const dds_liveliness_changed_status_t& st) {
    if (stopped_ns != 0 && st.not_alive_count_change > 0 && not_alive_ns == 0) {
      not_alive_ns = clock.now_ns();
    }
    finish();
  });
  auto tick = exec.add_timer(strand, 10'000'000, [&] {
    if (seq < 20) {
      writer.write(chatter(++seq));
    } else if (stopped_ns == 0) {
      stopped_ns = clock.now_ns();  // the writer goes quiet from here on
    }
  });
  auto limit = exec.add_timer(strand, 3'000'000'000, [&] { exec.stop(); });
  exec.set_active(strand, true);
  exec.spin();
  ASSERT_NE(stopped_ns, 0);
  ASSERT_NE(deadline_ns, 0) << "no deadline-missed event";
  ASSERT_NE(not_alive_ns, 0) << "no liveliness-lost event";
  // Both within a few lease periods of the last write.
  EXPECT_LT(deadline_ns - stopped_ns, 500'000'000);
  EXPECT_LT(not_alive_ns - stopped_ns, 500'000'000);
}

TEST(Endpoint, latched_sample_reaches_a_late_reader) {
  const Participant participant(test_domain());
  const Clock clock;
  const std::string topic = unique_topic("latched");
  Writer<Chatter> writer(participant, topic, airpath::core::qos_profile("latched"), &clock);
  writer.write(chatter(7));
  Executor exec(participant, clock, 1);
  auto& strand = exec.create_strand("late");
  uint64_t got = 0;
  Reader<Chatter> reader(participant, topic, airpath::core::qos_profile("latched"), exec, strand,
                         [&](const Chatter& m, const dds_sample_info_t&) {
                           got = m.seq;
                           exec.stop();
                         });
  auto limit = exec.add_timer(strand, 3'000'000'000, [&] { exec.stop(); });
  exec.set_active(strand, true);
  exec.spin();
  EXPECT_EQ(got, 7u);
}

// Every named profile yields a reader and writer Cyclone accepts and that match each other.
TEST(Endpoint, every_profile_creates_matching_endpoints) {
  const Participant participant(test_domain());
  const Clock clock;
  for (const auto& name : airpath::core::qos_profile_names()) {
    const std::string topic = unique_topic(("profile_" + name).c_str());
    const QosSpec q = airpath::core::qos_profile(name);
    Reader<Chatter> reader(participant, topic, q);
    Writer<Chatter> writer(participant, topic, q, &clock);
    EXPECT_EQ(writer.matched_readers(), 1u) << name;
    writer.write(chatter(1));
    EXPECT_EQ(reader.take([](const Chatter& m, const dds_sample_info_t&) { EXPECT_EQ(m.seq, 1u); }),
              1u) << name;
  }
}

// read() leaves samples in the reader and must see all of them, however many there are.
TEST(Endpoint, read_sees_every_sample_of_a_deep_history_and_leaves_them) {
  const Participant participant(test_domain());
  const Clock clock;
  const std::string topic = unique_topic("deep");
  QosSpec q = airpath::core::qos_profile("events");  // keep last 100
  Reader<Chatter> reader(participant, topic, q);
  Writer<Chatter> writer(participant, topic, q, &clock);
  for (uint64_t i = 1; i <= 40; ++i) writer.write(chatter(i));
  uint64_t sum = 0;
  EXPECT_EQ(reader.read([&](const Chatter& m, const dds_sample_info_t&) { sum += m.seq; }), 40u);
  EXPECT_EQ(sum, 40u * 41u / 2u);  // 1 + 2 + ... + 40, each once
  EXPECT_EQ(reader.take([](const Chatter&, const dds_sample_info_t&) {}), 40u);
}

// A writer whose clock restarted (source time stepped back) is not filtered out forever.
TEST(Endpoint, time_based_filter_restarts_when_source_time_steps_back) {
  const Participant participant(test_domain());
  const Clock clock;
  const std::string topic = unique_topic("tbf_back");
  QosSpec rq = airpath::core::qos_profile("events");
  rq.time_based_filter_s = 0.1;
  Reader<Chatter> reader(participant, topic, rq);
  Writer<Chatter> writer(participant, topic, airpath::core::qos_profile("events"), &clock);
  const int64_t t = 10'000'000'000;
  writer.write(chatter(1), t);
  writer.write(chatter(2), t + 50'000'000);       // within 100 ms: dropped
  writer.write(chatter(3), t - 1'000'000'000);    // clock went back 1 s: accepted, new origin
  writer.write(chatter(4), t - 1'000'000'000 + 200'000'000);  // 200 ms later: accepted
  std::vector<uint64_t> got;
  reader.take([&](const Chatter& m, const dds_sample_info_t&) { got.push_back(m.seq); });
  EXPECT_EQ(got, (std::vector<uint64_t>{1, 3, 4}));
}
