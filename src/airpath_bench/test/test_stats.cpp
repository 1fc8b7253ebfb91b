// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <vector>

#include "stats.hpp"

using airpath::bench::percentile;
using airpath::bench::summarize_one_way;

TEST(Percentile, nearest_rank_of_one_to_hundred) {
  std::vector<int64_t> v;
  for (int64_t i = 1; i <= 100; ++i) {
    v.push_back(i);
  }
  // rank = ceil(p * 100 / 100) = p, and value k has rank k.
  EXPECT_EQ(percentile(v, 50), 50);
  EXPECT_EQ(percentile(v, 99), 99);
  EXPECT_EQ(percentile(v, 100), 100);
}

TEST(Percentile, rounds_rank_up_for_small_sets) {
  const std::vector<int64_t> v{10, 20, 30};
  // ceil(0.5 * 3) = 2 -> 20; ceil(0.9 * 3) = 3 -> 30; ceil(0.01 * 3) = 1 -> 10.
  EXPECT_EQ(percentile(v, 50), 20);
  EXPECT_EQ(percentile(v, 90), 30);
  EXPECT_EQ(percentile(v, 1), 10);
}

TEST(Percentile, throws_on_empty_or_bad_percent) {
  EXPECT_THROW((void)percentile({}, 50), std::invalid_argument);
  EXPECT_THROW((void)percentile({1}, 0), std::invalid_argument);
  EXPECT_THROW((void)percentile({1}, 101), std::invalid_argument);
}

TEST(SummarizeOneWay, halves_round_trips_and_converts_to_us) {
  // Unsorted RTTs 40, 20, 60, 80 µs -> one way 10, 20, 30, 40 µs; median rank 2 -> 20 µs.
  const auto s = summarize_one_way({40'000, 20'000, 60'000, 80'000});
  EXPECT_EQ(s.samples, 4u);
  EXPECT_DOUBLE_EQ(s.median_us, 20.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 40.0);
  EXPECT_DOUBLE_EQ(s.max_us, 40.0);
}

TEST(SummarizeOneWay, empty_input_gives_zero_samples) {
  EXPECT_EQ(summarize_one_way({}).samples, 0u);
}
