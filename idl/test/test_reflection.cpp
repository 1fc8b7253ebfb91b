// The generated reflection (visit, traits, enum names) and the helpers built on it.

#include <gtest/gtest.h>

#include <cstdint>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "airpath_msgs/compare.hpp"
#include "airpath_msgs/example.hpp"
#include "airpath_msgs/reflection.hpp"
#include "type_list_test_types.hpp"

namespace airpath::msg {
namespace {

template <class T>
class EveryTopicType : public ::testing::Test {};
TYPED_TEST_SUITE(EveryTopicType, internal::AllTopicTestTypes, internal::TopicTypeNames);

TYPED_TEST(EveryTopicType, find_type_returns_its_descriptor_when_given_its_name) {
  using T = TypeParam;
  const TypeInfo* info = find_type(TypeSupport<T>::kTypeName);
  ASSERT_NE(info, nullptr);
  EXPECT_STREQ(info->name, TypeSupport<T>::kTypeName);
  EXPECT_EQ(info->descriptor, TypeSupport<T>::descriptor());
  EXPECT_EQ(info->size, sizeof(T));
  EXPECT_STREQ(info->descriptor->m_typename, TypeSupport<T>::kTypeName);
}

TYPED_TEST(EveryTopicType, fill_example_is_deterministic_when_seed_is_equal) {
  using T = TypeParam;
  Arena arena;
  T a{};
  T b{};
  T c{};
  fill_example(a, arena, 1);
  fill_example(b, arena, 1);
  fill_example(c, arena, 2);
  EXPECT_TRUE(equal(a, b));
  EXPECT_FALSE(equal(a, c));
  EXPECT_FALSE(equal(a, T{}));
}

TYPED_TEST(EveryTopicType, to_yaml_through_type_info_matches_the_template) {
  using T = TypeParam;
  Arena arena;
  T m{};
  fill_example(m, arena, 3);
  std::ostringstream os;
  find_type(TypeSupport<T>::kTypeName)->to_yaml(&m, os);
  EXPECT_EQ(os.str(), to_yaml(m));
}

TEST(TypeTable, lists_every_topic_type_once) {
  EXPECT_EQ(all_types().size(), std::tuple_size_v<AllTopicTypes>);
  for (const TypeInfo& info : all_types()) EXPECT_EQ(find_type(info.name), &info);
}

TEST(TypeTable, find_type_returns_null_when_name_is_unknown) {
  EXPECT_EQ(find_type("airpath::msg::NoSuchType"), nullptr);
  EXPECT_EQ(find_type("Pose2D"), nullptr);
  EXPECT_EQ(find_type(""), nullptr);
  // @nested structs are no topic types.
  EXPECT_EQ(find_type("airpath::msg::Header"), nullptr);
}

TEST(Visit, calls_fields_in_idl_order) {
  Pose2D pose{};
  std::vector<std::string> names;
  visit(pose, [&](const char* name, auto&) { names.emplace_back(name); });
  const std::vector<std::string> expected{"header",  "robot_id", "x_m",        "y_m",   "yaw_rad",
                                          "v_m_s",   "w_rad_s",  "covariance", "source"};
  EXPECT_EQ(names, expected);
}

TEST(Visit, gives_references_to_the_fields) {
  Pose2D pose{};
  visit(pose, [](const char*, auto& field) {
    if constexpr (std::is_same_v<std::remove_reference_t<decltype(field)>, double>) field = 2.5;
  });
  EXPECT_EQ(pose.x_m, 2.5);
  EXPECT_EQ(pose.w_rad_s, 2.5);
}

TEST(Traits, mark_key_fields_and_topics) {
  EXPECT_EQ(StructTraits<Pose2D>::kKeyNames.size(), 1u);
  EXPECT_EQ(StructTraits<Pose2D>::kKeyNames[0], "robot_id");
  EXPECT_EQ(StructTraits<Diagnostics>::kKeyNames[0], "name");
  EXPECT_TRUE(StructTraits<Chatter>::kKeyNames.empty());
  EXPECT_TRUE(StructTraits<Pose2D>::kIsTopic);
  EXPECT_FALSE(StructTraits<Header>::kIsTopic);
  EXPECT_FALSE(StructTraits<GesturePoint>::kIsTopic);
  static_assert(TopicType<Pose2D> && !TopicType<Header> && IdlStruct<Header>);
}

TEST(EnumNames, round_trip_for_every_enumerator) {
  for (PoseSource v : EnumTraits<PoseSource>::kValues) {
    // Start from another enumerator, so a no-op from_string cannot pass.
    PoseSource back = v == airpath_msg_POSE_SOURCE_FUSED ? airpath_msg_POSE_SOURCE_MOCAP
                                                         : airpath_msg_POSE_SOURCE_FUSED;
    ASSERT_NE(to_string(v), nullptr);
    ASSERT_TRUE(from_string(to_string(v), back));
    EXPECT_EQ(back, v);
  }
  EXPECT_STREQ(to_string(airpath_msg_DIAG_STALE), "DIAG_STALE");
  EXPECT_STREQ(to_string(airpath_msg_GESTURE_CANCEL), "GESTURE_CANCEL");
}

TEST(EnumNames, from_string_rejects_unknown_names) {
  DiagnosticLevel level = airpath_msg_DIAG_WARN;
  EXPECT_FALSE(from_string("DIAG_FINE", level));
  EXPECT_FALSE(from_string("diag_ok", level));
  EXPECT_EQ(level, airpath_msg_DIAG_WARN);
}

TEST(ToYaml, prints_nested_structs_indented_and_enums_by_name) {
  Pose2D pose{};
  pose.header.stamp_ns = 1000;
  char frame[] = "map";
  pose.header.frame_id = frame;
  pose.robot_id = 3;
  pose.x_m = 1.0;
  pose.y_m = -0.5;
  pose.covariance[0] = 0.25;
  pose.source = airpath_msg_POSE_SOURCE_MOCAP;
  EXPECT_EQ(to_yaml(pose),
            "header:\n"
            "  stamp_ns: 1000\n"
            "  frame_id: map\n"
            "robot_id: 3\n"
            "x_m: 1.0\n"
            "y_m: -0.5\n"
            "yaw_rad: 0.0\n"
            "v_m_s: 0.0\n"
            "w_rad_s: 0.0\n"
            "covariance:\n"
            "- 0.25\n- 0.0\n- 0.0\n- 0.0\n- 0.0\n- 0.0\n- 0.0\n- 0.0\n- 0.0\n"
            "source: POSE_SOURCE_MOCAP\n");
}

TEST(ToYaml, prints_struct_sequences_as_lists_of_maps) {
  GesturePoint points[2] = {{10, 1.5, 2.0}, {20, 3.0, 4.5}};
  Gesture gesture{};
  gesture.points._buffer = points;
  gesture.points._length = 2;
  gesture.points._maximum = 2;
  const std::string yaml = to_yaml(gesture);
  EXPECT_NE(yaml.find("points:\n"
                      "- stamp_ns: 10\n"
                      "  x_px: 1.5\n"
                      "  y_px: 2.0\n"
                      "- stamp_ns: 20\n"
                      "  x_px: 3.0\n"
                      "  y_px: 4.5\n"),
            std::string::npos)
      << yaml;
  // A null string prints as an empty one.
  EXPECT_NE(yaml.find("  frame_id: ''\n"), std::string::npos) << yaml;
}

TEST(ToYaml, shows_first_32_octets_when_sequence_is_longer) {
  uint8_t bytes[100] = {};
  for (int i = 0; i < 100; ++i) bytes[i] = static_cast<uint8_t>(i);
  Image image{};
  image.data._buffer = bytes;
  image.data._length = 100;
  image.data._maximum = 100;
  const std::string yaml = to_yaml(image);
  EXPECT_NE(yaml.find("data:\n- 0\n- 1\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("- 31\n- ... (100 items)\n"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("- 32\n"), std::string::npos) << yaml;
}

TEST(ToYaml, prints_empty_sequences_as_empty_lists) {
  CompressedImage image{};
  EXPECT_NE(to_yaml(image).find("\ndata: []\n"), std::string::npos);
}

TEST(ToYaml, quotes_strings_only_when_yaml_needs_it) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"hello world", "hello world"}, {"", "''"},          {"true", "'true'"},
      {"42", "'42'"},                 {"a: b", "'a: b'"},  {"it's", "it's"},
      {"-x", "'-x'"},                 {"'q'", "'''q'''"},  {"line\nbreak", "\"line\\nbreak\""},
      {"No", "'No'"},                 {" pad", "' pad'"},  {"x #y", "'x #y'"},
  };
  for (const Case& c : cases) {
    Chatter chatter{};
    chatter.text = const_cast<char*>(c.text);
    EXPECT_NE(to_yaml(chatter).find(std::string("\ntext: ") + c.expected + "\n"),
              std::string::npos)
        << "text " << c.text;
  }
}

TEST(Equal, detects_a_change_in_any_nested_field) {
  Arena arena;
  Trajectory a{};
  Trajectory b{};
  fill_example(a, arena, 5);
  fill_example(b, arena, 5);
  ASSERT_TRUE(equal(a, b));
  b.points._buffer[2].a_m_s2 += 1.0;
  EXPECT_FALSE(equal(a, b));
  b.points._buffer[2].a_m_s2 = a.points._buffer[2].a_m_s2;
  b.points._length = 2;
  EXPECT_FALSE(equal(a, b));
  b.points._length = 3;
  b.header.frame_id = arena.make_string("other");
  EXPECT_FALSE(equal(a, b));
}

TEST(Equal, compares_strings_by_content_and_null_as_empty) {
  Chatter a{};
  Chatter b{};
  char text_a[] = "hi";
  char text_b[] = "hi";
  char empty[] = "";
  a.text = text_a;
  b.text = text_b;
  EXPECT_TRUE(equal(a, b));
  a.text = nullptr;
  b.text = empty;
  EXPECT_TRUE(equal(a, b));
}

TEST(FillExample, sets_every_field_to_a_non_default_value) {
  Arena arena;
  MocapRigidBody m{};
  fill_example(m, arena, 0);
  EXPECT_NE(m.header.stamp_ns, 0);
  ASSERT_NE(m.header.frame_id, nullptr);
  EXPECT_NE(std::string(m.header.frame_id), "");
  EXPECT_NE(m.id, 0);
  for (double p : m.position_m) EXPECT_NE(p, 0.0);
  for (double q : m.orientation_xyzw) EXPECT_NE(q, 0.0);
  EXPECT_TRUE(m.tracking_valid);

  Diagnostics d{};
  fill_example(d, arena, 0);
  EXPECT_NE(d.level, airpath_msg_DIAG_OK);
  ASSERT_EQ(d.values._length, 3u);
  for (uint32_t i = 0; i < d.values._length; ++i) {
    EXPECT_NE(std::string(d.values._buffer[i].key), "");
    EXPECT_NE(std::string(d.values._buffer[i].value), "");
  }
}

}  // namespace
}  // namespace airpath::msg
