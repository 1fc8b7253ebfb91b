// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <tuple>

#include "airpath_core/endpoint.hpp"
#include "airpath_core/testing.hpp"
#include "airpath_msgs/compare.hpp"
#include "airpath_msgs/example.hpp"
#include "airpath_msgs/type_list.hpp"

namespace {

template <class Tuple>
struct AsGtestTypes;
template <class... T>
struct AsGtestTypes<std::tuple<T...>> {
  using type = ::testing::Types<T...>;
};

struct TypeNames {
  template <class T>
  static std::string GetName(int) {
    const std::string name = airpath::msg::TypeSupport<T>::kTypeName;
    return name.substr(name.rfind(':') + 1);
  }
};

template <class T>
class RoundTrip : public ::testing::Test {};
TYPED_TEST_SUITE(RoundTrip, AsGtestTypes<airpath::msg::AllTopicTypes>::type, TypeNames);

}  // namespace

// Every message type, filled with non-default values in every field (strings, sequences of
// nested structs, arrays), goes through Writer<T> and comes back equal from Reader<T>'s
// loaned take, delivered to a callback by the executor.
TYPED_TEST(RoundTrip, typed_write_and_loaned_take_preserve_every_field) {
  using T = TypeParam;
  const airpath::core::Participant participant(airpath::core::testing::test_domain());
  const airpath::core::Clock clock;
  airpath::core::Executor exec(participant, clock, 1);
  auto& strand = exec.create_strand("reader");
  const std::string topic = std::string("roundtrip_") + std::to_string(getpid());
  airpath::msg::Arena arena;
  T sent{};
  airpath::msg::fill_example(sent, arena, 42);
  bool equal = false;
  int received = 0;
  airpath::core::Reader<T> reader(participant, topic, airpath::core::qos_profile("events"), exec,
                                  strand, [&](const T& got, const dds_sample_info_t& info) {
                                    ++received;
                                    equal = airpath::msg::equal(got, sent);
                                    EXPECT_EQ(info.source_timestamp, 1234);
                                    exec.stop();
                                  });
  airpath::core::Writer<T> writer(participant, topic, airpath::core::qos_profile("events"), &clock);
  writer.write(sent, 1234);
  auto limit = exec.add_timer(strand, 5'000'000'000, [&] { exec.stop(); });
  exec.set_active(strand, true);
  exec.spin();
  EXPECT_EQ(received, 1);
  EXPECT_TRUE(equal);
}
