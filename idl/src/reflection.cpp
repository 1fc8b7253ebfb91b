#include "airpath_msgs/reflection.hpp"

#include <array>
#include <tuple>

#include "airpath_msgs/type_list.hpp"

namespace airpath::msg {

namespace {

template <class... T>
std::array<TypeInfo, sizeof...(T)> make_type_table(std::tuple<T...>*) {
  return {make_type_info<T>()...};
}

}  // namespace

std::span<const TypeInfo> all_types() noexcept {
  static const auto kTypes = make_type_table(static_cast<AllTopicTypes*>(nullptr));
  return kTypes;
}

const TypeInfo* find_type(std::string_view type_name) noexcept {
  for (const TypeInfo& info : all_types()) {
    if (type_name == info.name) return &info;
  }
  return nullptr;
}

}  // namespace airpath::msg
