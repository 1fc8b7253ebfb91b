// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cstdlib>

#include "airpath_core/clock.hpp"
#include "airpath_core/error.hpp"

using airpath::core::Clock;

TEST(Clock, scaled_clock_runs_rate_times_faster_from_its_epoch) {
  const Clock clock(10.0);
  const auto t0 = std::chrono::steady_clock::now();
  // at_steady is exact: 20 ms of steady time is 200 ms of clock time at rate 10.
  const int64_t a = clock.at_steady(t0);
  const int64_t b = clock.at_steady(t0 + std::chrono::milliseconds(20));
  EXPECT_EQ(b - a, 200'000'000);
}

TEST(Clock, clocks_sharing_an_epoch_agree_whenever_they_were_created) {
  // A deploy clock at rate 5 whose epoch was 2 s of wall time ago reads epoch + 10 s now,
  // for a process that creates its clock now just as for one that did at the epoch.
  const int64_t wall_now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch()).count();
  const int64_t epoch = wall_now - 2'000'000'000;
  const Clock late(5.0, epoch);
  EXPECT_NEAR(static_cast<double>(late.now_ns() - epoch) * 1e-9, 10.0, 0.05);
  const Clock early(5.0, epoch);
  EXPECT_LT(std::abs(late.now_ns() - early.now_ns()), 5'000'000);
  // Rate 1: the clock is the system clock.
  const Clock plain(1.0, epoch);
  EXPECT_NEAR(static_cast<double>(plain.now_ns() - wall_now) * 1e-9, 0.0, 0.05);
}

TEST(Clock, real_wait_is_the_clock_interval_divided_by_the_rate) {
  const Clock clock(4.0);
  const int64_t target = clock.now_ns() + 400'000'000;  // 400 ms of clock time
  const int64_t real = clock.real_ns_until(target);
  EXPECT_LE(real, 100'000'000);
  EXPECT_GT(real, 90'000'000);
}

TEST(Clock, rejects_non_positive_rate) {
  EXPECT_THROW(Clock(0.0), airpath::core::ConfigError);
  EXPECT_THROW(Clock(-1.0), airpath::core::ConfigError);
}
