// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "airpath_core/executor.hpp"
#include "airpath_core/testing.hpp"

using airpath::core::Clock;
using airpath::core::Executor;
using airpath::core::Participant;

namespace {

using airpath::core::testing::test_domain;

// Keeps the maximum of 'value' seen in 'max'.
void raise_max(std::atomic<int>& max, int value) {
  int seen = max.load();
  while (value > seen && !max.compare_exchange_weak(seen, value)) {
  }
}

}  // namespace

TEST(Executor, timer_ticks_at_absolute_deadlines_on_a_scaled_clock) {
  const Participant participant(test_domain());
  const Clock clock(5.0);  // 5x real time: 100 ms of clock time is 20 ms of real time
  Executor exec(participant, clock, 1);
  auto& strand = exec.create_strand("timer");
  std::vector<int64_t> ticks;
  const int64_t period_ns = 100'000'000;
  auto reg = exec.add_timer(strand, period_ns, [&] {
    ticks.push_back(clock.now_ns());
    if (ticks.size() == 4) {
      // One slow callback (half a period): a timer re-armed from "now" would shift every later
      // tick by at least this much; one on absolute deadlines returns to its grid.
      const int64_t until = clock.now_ns() + period_ns / 2;
      while (clock.now_ns() < until) {
      }
    }
    if (ticks.size() == 30) exec.stop();
  });
  const int64_t start = clock.now_ns();
  exec.set_active(strand, true);
  const auto t0 = std::chrono::steady_clock::now();
  exec.spin();
  const double real_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(ticks.size(), 30u);
  // 30 ticks of 100 ms clock time = 3 s of clock time = 0.6 s of real time.
  EXPECT_GT(real_s, 0.5);
  EXPECT_LT(real_s, 6.0);
  // Deadlines are start + d * period (d = 1, 2, ...). Each tick belongs to the last deadline
  // before it; a tick that fell due while the machine was busy elsewhere is skipped, not
  // queued, so the deadline index of tick k is at least k + 1 and strictly increasing.
  std::vector<int64_t> lateness;
  int64_t previous_deadline = 0;
  for (size_t k = 0; k < ticks.size(); ++k) {
    const int64_t deadline = (ticks[k] - start) / period_ns;
    EXPECT_GE(deadline, static_cast<int64_t>(k + 1)) << "tick " << k << " came early";
    EXPECT_GT(deadline, previous_deadline) << "two ticks for one deadline at tick " << k;
    previous_deadline = deadline;
    lateness.push_back(ticks[k] - start - deadline * period_ns);
  }
  std::vector<int64_t> sorted = lateness;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_LT(sorted[sorted.size() / 2], period_ns / 4) << "median lateness";
  // No drift after the slow tick: some later tick is back within a quarter period of its deadline
  // (measured on the scaled clock, so 5 ms of real time here).
  EXPECT_LT(*std::min_element(lateness.begin() + 10, lateness.end()), period_ns / 4);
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
