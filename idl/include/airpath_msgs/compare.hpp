#ifndef AIRPATH_MSGS__COMPARE_HPP_
#define AIRPATH_MSGS__COMPARE_HPP_

// Deep comparison of airpath::msg samples.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "airpath_msgs/msgs.hpp"
#include "airpath_msgs/traits.hpp"

namespace airpath::msg {

namespace internal {

template <class T>
bool equal_value(const T& a, const T& b) noexcept {
  if constexpr (std::is_same_v<T, char*> || std::is_same_v<T, const char*>) {
    // A null string and "" have the same content.
    return std::strcmp(a != nullptr ? a : "", b != nullptr ? b : "") == 0;
  } else if constexpr (IdlBoundedString<T>) {
    return std::strncmp(a, b, std::extent_v<T>) == 0;
  } else if constexpr (std::is_floating_point_v<T>) {
    return a == b || (std::isnan(a) && std::isnan(b));
  } else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
    return a == b;
  } else if constexpr (std::is_array_v<T>) {
    for (size_t i = 0; i < std::extent_v<T>; ++i) {
      if (!equal_value(a[i], b[i])) return false;
    }
    return true;
  } else if constexpr (IdlSequence<T>) {
    if (a._length != b._length) return false;
    for (uint32_t i = 0; i < a._length; ++i) {
      if (!equal_value(a._buffer[i], b._buffer[i])) return false;
    }
    return true;
  } else {
    static_assert(IdlStruct<T>, "not an airpath_msgs field type");
    bool same = true;
    StructTraits<T>::for_each_field_pair(a, b, [&](const char*, const auto& x, const auto& y) {
      same = same && equal_value(x, y);
    });
    return same;
  }
}

}  // namespace internal

/// True if 'a' and 'b' hold the same data: every field, strings and bounded strings by content
/// (null equals ""), sequences by length and items (not by _maximum or _release), arrays item by
/// item, NaN equal to NaN.
template <IdlStruct T>
bool equal(const T& a, const T& b) noexcept {
  return internal::equal_value(a, b);
}

}  // namespace airpath::msg

#endif  // AIRPATH_MSGS__COMPARE_HPP_
