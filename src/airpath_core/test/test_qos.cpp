// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "airpath_core/error.hpp"
#include "airpath_core/qos.hpp"

using airpath::core::ConfigError;
using airpath::core::QosSpec;

namespace {

QosSpec with(const char* profile, const char* yaml) {
  return airpath::core::apply_qos_overrides(airpath::core::qos_profile(profile), YAML::Load(yaml));
}

}  // namespace

TEST(Qos, profiles_match_the_design_table) {
  const QosSpec sensor = airpath::core::qos_profile("sensor");
  EXPECT_EQ(sensor.reliability, airpath::core::Reliability::kBestEffort);
  EXPECT_EQ(sensor.depth, 1);
  const QosSpec latched = airpath::core::qos_profile("latched");
  EXPECT_EQ(latched.reliability, airpath::core::Reliability::kReliable);
  EXPECT_EQ(latched.durability, airpath::core::Durability::kTransientLocal);
  const QosSpec pose = airpath::core::qos_profile("pose");
  EXPECT_EQ(pose.ownership, airpath::core::Ownership::kExclusive);
  EXPECT_GT(pose.liveliness_lease_s, 0.0);
}

TEST(Qos, overrides_apply_every_policy) {
  const QosSpec q = with("sensor", R"(
    reliability: reliable
    history: keep_all
    durability: transient_local
    deadline_s: 0.5
    liveliness: manual_by_topic
    liveliness_lease_s: 0.2
    lifespan_s: 3
    ownership: exclusive
    ownership_strength: 7
    time_based_filter_s: 0.02)");
  EXPECT_EQ(q.reliability, airpath::core::Reliability::kReliable);
  EXPECT_EQ(q.history, airpath::core::History::kKeepAll);
  EXPECT_EQ(q.durability, airpath::core::Durability::kTransientLocal);
  EXPECT_DOUBLE_EQ(q.deadline_s, 0.5);
  EXPECT_EQ(q.liveliness, airpath::core::Liveliness::kManualByTopic);
  EXPECT_DOUBLE_EQ(q.liveliness_lease_s, 0.2);
  EXPECT_DOUBLE_EQ(q.lifespan_s, 3.0);
  EXPECT_EQ(q.ownership, airpath::core::Ownership::kExclusive);
  EXPECT_EQ(q.ownership_strength, 7);
  EXPECT_DOUBLE_EQ(q.time_based_filter_s, 0.02);
  // The cyclone conversion accepts every value set above.
  const airpath::core::DdsQos dds(q);
  EXPECT_NE(dds.get(), nullptr);
}

TEST(Qos, profile_key_replaces_the_base_before_other_keys) {
  const QosSpec q = with("sensor", "{depth: 5, profile: latched}");
  EXPECT_EQ(q.durability, airpath::core::Durability::kTransientLocal);
  EXPECT_EQ(q.depth, 5);
}

TEST(Qos, bad_input_names_the_key_and_line) {
  try {
    (void)with("sensor", "depth: 1\nreliabilty: reliable\n");
    FAIL() << "typo accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("reliabilty"), std::string::npos);
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_THROW((void)with("sensor", "reliability: sometimes"), ConfigError);
  EXPECT_THROW((void)with("sensor", "depth: many"), ConfigError);
  EXPECT_THROW((void)with("sensor", "depth: 0"), ConfigError);
  EXPECT_THROW((void)with("sensor", "deadline_s: -1"), ConfigError);
  EXPECT_THROW((void)with("sensor", "deadline_s: 1e12"), ConfigError);  // would overflow ns
  EXPECT_THROW((void)with("sensor", "{deadline_s: 0.01, time_based_filter_s: 0.1}"), ConfigError);
  EXPECT_THROW((void)airpath::core::qos_profile("fast"), ConfigError);
}
