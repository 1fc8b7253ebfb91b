// Copyright 2026 airpath developers. Apache-2.0.
// `airpath topic list|echo|hz` against a running deploy of the example components.
#include <signal.h>

#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "system_fixture.hpp"

using airpath::cli::CommandResult;
using airpath::cli::Subprocess;
using airpath::system_tests::count_of;
using airpath::system_tests::kCommandTimeout;
using airpath::system_tests::SystemTest;

namespace {

/// A talker at 20 Hz with a listener on sys/chatter, and a latched talker that says one thing
/// once on sys/latched (transient local: a late reader still gets it).
std::string bus_deploy(const std::string& domain) {
  return "domain_id: " + domain + "\n"
         "processes:\n"
         "  speakers:\n"
         "    components:\n"
         "      talker:\n"
         "        type: airpath_examples::Talker\n"
         "        params: {period_s: 0.05}\n"
         "        remap: {chatter: sys/chatter}\n"
         "      latch:\n"
         "        type: airpath_examples::Talker\n"
         "        params: {period_s: 0.05, count: 1, text: latched}\n"
         "        remap: {chatter: sys/latched}\n"
         "        qos: {chatter: {durability: transient_local, depth: 1}}\n"
         "  ear:\n"
         "    components:\n"
         "      listener:\n"
         "        type: airpath_examples::Listener\n"
         "        remap: {chatter: sys/chatter}\n";
}

/// Runs the bus deploy for the whole test; stops it (SIGTERM) at the end.
class TopicTools : public SystemTest {
 protected:
  void SetUp() override {
    SystemTest::SetUp();
    bus_ = std::make_unique<Subprocess>(
      airpath({"run", write("deploy.yaml", bus_deploy(domain())), "--duration", "120"}));
  }
  void TearDown() override {
    bus_->signal(SIGTERM);
    const CommandResult r = bus_->wait(kCommandTimeout);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    SystemTest::TearDown();
  }

  /// `airpath --domain D topic args...`.
  CommandResult topic(std::vector<std::string> args) const {
    args.insert(args.begin(), {"--domain", domain(), "topic"});
    return run(args);
  }

  std::unique_ptr<Subprocess> bus_;
};

}  // namespace

TEST_F(TopicTools, list_shows_topics_types_and_endpoint_counts) {
  // The echo returns once the talker is up, so one list round (3 s) sees every endpoint.
  ASSERT_EQ(topic({"echo", "sys/chatter", "--count", "1", "--wait", "30"}).exit_code, 0);
  const CommandResult r = topic({"list", "--wait", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  bool chatter = false;
  bool latched = false;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string name, type, writers, readers;
    words >> name >> type >> writers >> readers;
    if (name == "sys/chatter") {
      chatter = true;
      EXPECT_EQ(type, "airpath::msg::Chatter");
      EXPECT_EQ(writers, "1");
      EXPECT_EQ(readers, "1");
    } else if (name == "sys/latched") {
      latched = true;
      EXPECT_EQ(writers, "1");
      EXPECT_EQ(readers, "0");
    }
  }
  EXPECT_TRUE(chatter) << r.out << r.err;
  EXPECT_TRUE(latched) << r.out << r.err;
  EXPECT_NE(r.out.find("TOPIC"), std::string::npos);
}

TEST_F(TopicTools, echo_prints_samples_as_yaml) {
  const CommandResult r = topic({"echo", "sys/chatter", "--count", "3", "--wait", "30"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count_of(r.out, "---\n"), 3u) << r.out;
  EXPECT_EQ(count_of(r.out, "text: hello\n"), 3u) << r.out;
  EXPECT_EQ(count_of(r.out, "header:\n  stamp_ns: "), 3u) << r.out;
  EXPECT_EQ(count_of(r.out, "\nseq: "), 3u) << r.out;
  EXPECT_EQ(count_of(r.out, "\nsent_ns: "), 3u) << r.out;
}

TEST_F(TopicTools, echo_gets_the_last_sample_of_a_latched_topic) {
  // The latch talker wrote its one sample long before this reader exists.
  ASSERT_EQ(topic({"echo", "sys/chatter", "--count", "1", "--wait", "30"}).exit_code, 0);
  const CommandResult r = topic({"echo", "sys/latched", "--count", "1", "--wait", "30"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seq: 1\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("text: latched\n"), std::string::npos) << r.out;
}

TEST_F(TopicTools, hz_reports_the_rate_once_per_second) {
  const CommandResult r = topic({"hz", "sys/chatter", "--duration", "3.5", "--wait", "30"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_GE(count_of(r.out, "average rate: "), 2u) << r.out;
  // The last line covers about 3 s of a 20 Hz talker.
  const std::string last = r.out.substr(r.out.rfind("average rate: "));
  const double rate = std::strtod(last.c_str() + 14, nullptr);
  EXPECT_GT(rate, 10.0) << last;
  EXPECT_LT(rate, 30.0) << last;
  for (const char* field : {" Hz  min: ", " s  max: ", " s  std dev: ", " s  window: "}) {
    EXPECT_NE(last.find(field), std::string::npos) << last;
  }
}

TEST_F(TopicTools, echo_of_an_unknown_topic_is_one_error_line) {
  const CommandResult r = topic({"echo", "sys/nothing", "--wait", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no writer of topic 'sys/nothing'"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}
