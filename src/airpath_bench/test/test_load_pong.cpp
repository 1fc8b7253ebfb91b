// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include "airpath_core/component_index.hpp"

// The host finds the benchmark's far end by its registered name and accepts default parameters.
TEST(LoadPong, index_loads_pong_with_defaults) {
  const airpath::core::ComponentIndex index;
  const auto& f = index.load("airpath_bench::Pong");
  EXPECT_EQ(f.type, "airpath_bench::Pong");
  EXPECT_NO_THROW(f.validate(YAML::Node()));
  EXPECT_TRUE(f.describe().empty());
  EXPECT_THROW(f.validate(YAML::Load("{depth: 2}")), airpath::core::ConfigError);
}
