// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "airpath_core/executor.hpp"

using airpath::core::Clock;
using airpath::core::Executor;
using airpath::core::Participant;

namespace {

dds_domainid_t test_domain() { return static_cast<dds_domainid_t>(30 + getpid() % 150); }

// Keeps the maximum of 'value' seen in 'max'.
void raise_max(std::atomic<int>& max, int value) {
  int seen = max.load();
  while (value > seen && !max.compare_exchange_weak(seen, value)) {
  }
}

}  // namespace

TEST(Executor, timer_ticks_at_absolute_deadlines_on_a_scaled_clock) {
  const Participant participant(test_domain());
  const Clock clock(10.0);  // 10x real time: 100 ms of clock time is 10 ms of real time
  Executor exec(participant, clock, 1);
  auto& strand = exec.create_strand("timer");
  std::vector<int64_t> ticks;
  const int64_t period_ns = 100'000'000;
  auto reg = exec.add_timer(strand, period_ns, [&] {
    ticks.push_back(clock.now_ns());
    if (ticks.size() == 30) exec.stop();
  });
  exec.set_active(strand, true);
  const auto t0 = std::chrono::steady_clock::now();
  exec.spin();
  const double real_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(ticks.size(), 30u);
  // 30 ticks of 100 ms clock time = 3 s of clock time = 0.3 s of real time.
  EXPECT_GT(real_s, 0.25);
  EXPECT_LT(real_s, 1.0);
  // No drift: deadlines are start + k * period, so the span of 29 intervals is 2.9 s of clock
  // time whatever the wake-up jitter of single ticks (allow 2 real ms = 20 clock ms per end).
  const double span_s = static_cast<double>(ticks.back() - ticks.front()) * 1e-9;
  EXPECT_NEAR(span_s, 2.9, 0.04);
  for (size_t i = 1; i < ticks.size(); ++i) {
    EXPECT_GT(ticks[i] - ticks[i - 1], period_ns / 2) << "tick " << i;
  }
}

TEST(Executor, callbacks_of_one_strand_never_overlap_while_two_strands_run_in_parallel) {
  const Participant participant(test_domain());
  const Clock clock;
  Executor exec(participant, clock, 3);
  struct Group {
    std::atomic<int> inside{0};
    std::atomic<int> max_inside{0};
    std::atomic<int> calls{0};
  };
  Group a;
  Group b;
  std::atomic<int> total_inside{0};
  std::atomic<int> max_total{0};
  std::vector<Executor::Registration> regs;
  for (Group* g : {&a, &b}) {
    auto& strand = exec.create_strand(g == &a ? "a" : "b");
    // Two timers on each strand that both fall due every ms: they could only overlap if the
    // strand let them.
    for (int k = 0; k < 2; ++k) {
      regs.push_back(exec.add_timer(strand, 1'000'000, [&, g] {
        raise_max(g->max_inside, ++g->inside);
        raise_max(max_total, ++total_inside);
        // Busy for 2 ms, so callbacks of the other strand have time to start meanwhile.
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
        while (std::chrono::steady_clock::now() < until) {
        }
        --total_inside;
        --g->inside;
        if (++g->calls >= 100 && a.calls >= 100 && b.calls >= 100) exec.stop();
      }));
    }
    exec.set_active(strand, true);
  }
  exec.spin();
  EXPECT_EQ(a.max_inside.load(), 1);
  EXPECT_EQ(b.max_inside.load(), 1);
  EXPECT_EQ(max_total.load(), 2) << "the two strands never ran at the same time";
}

TEST(Executor, guard_condition_wakes_the_waiter_and_inactive_strands_get_nothing) {
  const Participant participant(test_domain());
  const Clock clock;
  Executor exec(participant, clock, 1);
  auto& on = exec.create_strand("on");
  auto& off = exec.create_strand("off");
  airpath::core::GuardCondition guard(participant);
  int on_calls = 0;
  int off_calls = 0;
  auto r1 = exec.add_condition(on, guard.get(), [&] {
    guard.take();
    if (++on_calls == 3) {
      exec.stop();
    } else {
      guard.set(true);
    }
  });
  auto r2 = exec.add_timer(off, 1'000'000, [&] { ++off_calls; });
  exec.set_active(on, true);
  std::thread setter([&] { guard.set(true); });
  exec.spin();
  setter.join();
  EXPECT_EQ(on_calls, 3);
  EXPECT_EQ(off_calls, 0);
}

TEST(Executor, a_throwing_callback_goes_to_the_strand_error_handler) {
  const Participant participant(test_domain());
  const Clock clock;
  Executor exec(participant, clock, 2);
  auto& strand = exec.create_strand("thrower");
  std::string error;
  exec.set_error_handler(strand, [&](const std::exception& e) {
    error = e.what();
    exec.stop();
  });
  auto reg = exec.add_timer(strand, 1'000'000, [] { throw std::runtime_error("boom"); });
  exec.set_active(strand, true);
  exec.spin();
  EXPECT_EQ(error, "boom");
}
