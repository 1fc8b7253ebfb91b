// Copyright 2026 airpath developers. Apache-2.0.
// CycloneLogCapture: Cyclone's log is held, not printed, while a capture exists; discard() drops
// what came and what comes, so a refusal can be reported as one line of ours.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "airpath_core/entity.hpp"
#include "airpath_core/testing.hpp"

namespace core = airpath::core;

namespace {

// Cyclone refuses this configuration and says why in its log (an error per unknown element).
constexpr const char* kBadConfig = "<CycloneDDS><Domain><NoSuchElement/></Domain></CycloneDDS>";

// Asks Cyclone for a domain it refuses; returns whether it refused.
bool provoke_cyclone_log() {
  const dds_entity_t domain = dds_create_domain(core::testing::test_domain(), kBadConfig);
  if (domain >= 0) {
    (void)dds_delete(domain);
  }
  return domain < 0;
}

TEST(CycloneLogCapture, holds_cyclone_log_while_it_exists_then_prints_it) {
  std::optional<core::CycloneLogCapture> capture(std::in_place);
  testing::internal::CaptureStderr();
  ASSERT_TRUE(provoke_cyclone_log());
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  const std::string text = capture->text();
  EXPECT_NE(text.find("NoSuchElement"), std::string::npos) << text;
  EXPECT_EQ(text.find('\n'), std::string::npos) << "one line: " << text;

  testing::internal::CaptureStderr();
  capture.reset();
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_NE(printed.find("NoSuchElement"), std::string::npos) << printed;
}

TEST(CycloneLogCapture, discard_drops_what_was_logged_and_what_is_logged_after_it) {
  testing::internal::CaptureStderr();
  {
    core::CycloneLogCapture capture;
    ASSERT_TRUE(provoke_cyclone_log());
    capture.discard();
    EXPECT_EQ(capture.text(), "");
    ASSERT_TRUE(provoke_cyclone_log());
    EXPECT_EQ(capture.text(), "");
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(CycloneLogCapture, after_it_cyclone_prints_its_log_itself_again) {
  { core::CycloneLogCapture capture; }
  testing::internal::CaptureStderr();
  ASSERT_TRUE(provoke_cyclone_log());
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_NE(printed.find("NoSuchElement"), std::string::npos) << printed;
}

}  // namespace
