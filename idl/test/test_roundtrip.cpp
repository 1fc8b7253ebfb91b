// Every topic type goes through Cyclone DDS and back unchanged (raw C API, one participant).

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "airpath_msgs/compare.hpp"
#include "airpath_msgs/example.hpp"
#include "airpath_msgs/reflection.hpp"
#include "dds/dds.h"
#include "type_list_test_types.hpp"

namespace airpath::msg {
namespace {

// Deletes a DDS entity, and with a participant everything created under it.
class EntityGuard {
 public:
  explicit EntityGuard(dds_entity_t entity) : entity_(entity) {}
  EntityGuard(const EntityGuard&) = delete;
  EntityGuard& operator=(const EntityGuard&) = delete;
  ~EntityGuard() {
    if (entity_ > 0) dds_delete(entity_);
  }

 private:
  dds_entity_t entity_;
};

// One domain per test process; gtest_discover_tests runs each test in its own process.
dds_domainid_t test_domain() { return static_cast<dds_domainid_t>(getpid() % 200 + 20); }

template <class T>
class RoundTrip : public ::testing::Test {};
TYPED_TEST_SUITE(RoundTrip, internal::AllTopicTestTypes, internal::TopicTypeNames);

TYPED_TEST(RoundTrip, take_equals_written_sample_when_reader_precedes_writer) {
  using T = TypeParam;
  const dds_entity_t participant = dds_create_participant(test_domain(), nullptr, nullptr);
  ASSERT_GT(participant, 0) << dds_strretcode(participant);
  EntityGuard participant_guard(participant);

  const std::string topic_name = std::string("airpath_msgs_test_") +
                                 internal::TopicTypeNames::GetName<T>(0) + "_" +
                                 std::to_string(getpid());
  const dds_entity_t topic = dds_create_topic(participant, TypeSupport<T>::descriptor(),
                                              topic_name.c_str(), nullptr, nullptr);
  ASSERT_GT(topic, 0) << dds_strretcode(topic);

  dds_qos_t* qos = dds_create_qos();
  ASSERT_NE(qos, nullptr);
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(reader, 0) << dds_strretcode(reader);
  ASSERT_GT(writer, 0) << dds_strretcode(writer);

  const dds_entity_t readable = dds_create_readcondition(reader, DDS_ANY_STATE);
  ASSERT_GT(readable, 0) << dds_strretcode(readable);
  const dds_entity_t waitset = dds_create_waitset(participant);
  ASSERT_GT(waitset, 0) << dds_strretcode(waitset);
  dds_return_t rc = dds_waitset_attach(waitset, readable, readable);
  ASSERT_EQ(rc, DDS_RETCODE_OK) << dds_strretcode(rc);

  Arena arena;
  T sent{};
  fill_example(sent, arena, 7);
  rc = dds_write(writer, &sent);
  ASSERT_EQ(rc, DDS_RETCODE_OK) << dds_strretcode(rc);

  dds_attach_t triggered = 0;
  rc = dds_waitset_wait(waitset, &triggered, 1, DDS_SECS(5));
  ASSERT_EQ(rc, 1) << "no sample within 5 s: " << dds_strretcode(rc);

  void* samples[1] = {nullptr};  // null asks dds_take for a loan
  dds_sample_info_t infos[1];
  const dds_return_t taken = dds_take(reader, samples, infos, 1, 1);
  ASSERT_EQ(taken, 1) << dds_strretcode(taken);
  ASSERT_TRUE(infos[0].valid_data);
  const T& received = *static_cast<const T*>(samples[0]);
  EXPECT_TRUE(equal(received, sent));

  const std::string yaml = to_yaml(received);
  for (std::string_view field : StructTraits<T>::kFieldNames) {
    const std::string line_start = std::string(field) + ":";
    EXPECT_TRUE(yaml.starts_with(line_start) || yaml.find("\n" + line_start) != std::string::npos)
        << "no top-level '" << field << "' in\n" << yaml;
  }

  rc = dds_return_loan(reader, samples, taken);
  ASSERT_EQ(rc, DDS_RETCODE_OK) << dds_strretcode(rc);
}

}  // namespace
}  // namespace airpath::msg
