// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include "airpath_core/host.hpp"
#include "airpath_core/testing.hpp"

using airpath::core::ComponentIndex;

// The host loads both components by registered name from the installed index and configures
// them with defaults.
TEST(LoadExamples, index_lists_and_loads_both_types) {
  const ComponentIndex index;
  for (const char* type : {"airpath_examples::Talker", "airpath_examples::Listener"}) {
    const auto& f = index.load(type);
    EXPECT_EQ(f.type, type);
    EXPECT_NO_THROW(f.validate(YAML::Node()));
  }
  const auto params = index.load("airpath_examples::Talker").describe();
  ASSERT_EQ(params.size(), 3u);
  EXPECT_EQ(params[0].name, "period_s");
  EXPECT_EQ(params[0].unit, "s");
}

TEST(LoadExamples, talker_and_listener_exchange_messages_in_one_host) {
  airpath::core::ProcessSpec spec;
  spec.name = "test";
  spec.domain_id = airpath::core::testing::test_domain();
  spec.instances.push_back({"talker", "airpath_examples::Talker",
                            YAML::Load("{period_s: 0.01, count: 5}"), {}, {}, 1});
  spec.instances.push_back({"listener", "airpath_examples::Listener",
                            YAML::Load("{expected_count: 5}"), {}, {}, 2});
  airpath::core::Host host(spec, ComponentIndex());
  // The listener ends the run (exit 0) after 5 messages; the duration is only a bound.
  EXPECT_EQ(host.run(20.0), 0);
}
