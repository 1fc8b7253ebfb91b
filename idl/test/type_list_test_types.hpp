#ifndef AIRPATH_MSGS__TEST__TYPE_LIST_TEST_TYPES_HPP_
#define AIRPATH_MSGS__TEST__TYPE_LIST_TEST_TYPES_HPP_

#include <gtest/gtest.h>

#include <tuple>

#include "airpath_msgs/type_list.hpp"

namespace airpath::msg::internal {

template <class Tuple>
struct ToTestTypes;
template <class... T>
struct ToTestTypes<std::tuple<T...>> {
  using type = ::testing::Types<T...>;
};

/// AllTopicTypes as gtest typed-test parameters.
using AllTopicTestTypes = ToTestTypes<AllTopicTypes>::type;

/// Prints the IDL type name as the typed-test suffix instead of 0, 1, 2...
struct TopicTypeNames {
  template <class T>
  static std::string GetName(int) {
    std::string name = TypeSupport<T>::kTypeName;
    return name.substr(name.rfind(':') + 1);
  }
};

}  // namespace airpath::msg::internal

#endif  // AIRPATH_MSGS__TEST__TYPE_LIST_TEST_TYPES_HPP_
