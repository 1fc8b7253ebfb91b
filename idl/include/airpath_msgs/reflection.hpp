#ifndef AIRPATH_MSGS__REFLECTION_HPP_
#define AIRPATH_MSGS__REFLECTION_HPP_

// Run-time type table and YAML printing of airpath::msg samples, built on the generated visit().

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>

#include "airpath_msgs/msgs.hpp"
#include "airpath_msgs/traits.hpp"

namespace airpath::msg {

/// What a tool needs to handle a topic type known only by name.
struct TypeInfo {
  /// Registered type name, e.g. "airpath::msg::Pose2D".
  const char* name;
  /// For dds_create_topic.
  const dds_topic_descriptor_t* descriptor;
  /// sizeof the C sample, bytes.
  size_t size;
  /// Prints the sample that 'sample' points to as a YAML block (see to_yaml below).
  void (*to_yaml)(const void* sample, std::ostream& os);
};

/// The topic type registered as 'type_name', or nullptr if there is none.
const TypeInfo* find_type(std::string_view type_name) noexcept;

/// Every topic type of airpath_msgs, ordered as AllTopicTypes in airpath_msgs/type_list.hpp.
std::span<const TypeInfo> all_types() noexcept;

namespace internal {

/// Primitive sequences longer than this print only their first kYamlListLimit items.
inline constexpr size_t kYamlListLimit = 32;

template <class T>
inline constexpr bool kIsYamlScalar = std::is_arithmetic_v<T> || std::is_enum_v<T> ||
                                      std::is_same_v<T, char*> || std::is_same_v<T, const char*> ||
                                      IdlBoundedString<T>;

inline bool yaml_needs_quotes(std::string_view s) noexcept {
  if (s.empty() || s.front() == ' ' || s.back() == ' ' || s.back() == ':') return true;
  if (std::string_view("-?:,[]{}#&*!|>'\"%@`.+0123456789").find(s.front()) !=
      std::string_view::npos) {
    return true;
  }
  if (s.find(": ") != std::string_view::npos || s.find(" #") != std::string_view::npos) {
    return true;
  }
  for (const char* word : {"true", "false", "yes", "no", "on", "off", "null", "~", "y", "n"}) {
    const std::string_view w(word);
    if (s.size() == w.size()) {
      bool same = true;
      for (size_t i = 0; i < s.size(); ++i) {
        const char c = s[i];
        same = same && (c == w[i] || c == w[i] - 'a' + 'A');
      }
      if (same) return true;
    }
  }
  return false;
}

inline void yaml_string(std::string& out, const char* text) {
  const std::string_view s = text != nullptr ? std::string_view(text) : std::string_view();
  bool control = false;
  for (const char c : s) control = control || static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  if (control) {
    // Only double-quoted YAML can carry control characters, as escapes.
    out += '"';
    for (const char c : s) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (c == '\n') {
        out += "\\n";
      } else if (c == '\t') {
        out += "\\t";
      } else if (u < 0x20 || u == 0x7f) {
        constexpr char kHex[] = "0123456789abcdef";
        out += "\\x";
        out += kHex[u >> 4];
        out += kHex[u & 0xf];
      } else {
        out += c;
      }
    }
    out += '"';
  } else if (yaml_needs_quotes(s)) {
    out += '\'';
    for (const char c : s) {
      if (c == '\'') out += '\'';
      out += c;
    }
    out += '\'';
  } else {
    out += s;
  }
}

template <class T>
void yaml_scalar(std::string& out, const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    out += v ? "true" : "false";
  } else if constexpr (std::is_same_v<T, char>) {
    const char text[2] = {v, '\0'};
    yaml_string(out, text);
  } else if constexpr (std::is_same_v<T, char*> || std::is_same_v<T, const char*>) {
    yaml_string(out, v);
  } else if constexpr (IdlBoundedString<T>) {
    size_t n = 0;
    while (n < std::extent_v<T> && v[n] != '\0') ++n;
    yaml_string(out, std::string(v, n).c_str());
  } else if constexpr (std::is_enum_v<T>) {
    if constexpr (IdlEnum<T>) {
      const auto& values = EnumTraits<T>::kValues;
      for (size_t i = 0; i < values.size(); ++i) {
        if (values[i] == v) {
          out += EnumTraits<T>::kNames[i];
          return;
        }
      }
    }
    yaml_scalar(out, static_cast<std::underlying_type_t<T>>(v));
  } else if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(v)) {
      out += ".nan";
    } else if (std::isinf(v)) {
      out += v < 0 ? "-.inf" : ".inf";
    } else {
      char buf[64];
      const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
      const std::string_view text(buf, ec == std::errc() ? static_cast<size_t>(end - buf) : 0);
      out += text;
      // Keep floats recognisable as floats, as ros2 topic echo does ("1.0", not "1").
      if (text.find_first_of(".e") == std::string_view::npos) out += ".0";
    }
  } else {
    // int8_t and uint8_t (octet) are numbers, not characters.
    using Wide = std::conditional_t<std::is_signed_v<T>, long long, unsigned long long>;
    out += std::to_string(static_cast<Wide>(v));
  }
}

template <class T>
void yaml_struct_fields(std::string& out, int indent, const T& s);
template <class T>
void yaml_field(std::string& out, int indent, std::string_view key, const T& v);

// Items of a non-empty list, each "- item" at 'indent'.
template <class E>
void yaml_list_items(std::string& out, int indent, const E* items, size_t n) {
  const size_t shown = (kIsYamlScalar<E> && n > kYamlListLimit) ? kYamlListLimit : n;
  for (size_t i = 0; i < shown; ++i) {
    const E& item = items[i];
    if constexpr (kIsYamlScalar<E>) {
      out.append(static_cast<size_t>(indent), ' ');
      out += "- ";
      yaml_scalar(out, item);
      out += '\n';
    } else {
      // Render the item one level deeper, then turn its first indent into the "- " marker.
      std::string block;
      if constexpr (IdlSequence<E>) {
        if (item._length > 0) yaml_list_items(block, indent + 2, item._buffer, item._length);
      } else if constexpr (std::is_array_v<E>) {
        yaml_list_items(block, indent + 2, &item[0], std::extent_v<E>);
      } else {
        yaml_struct_fields(block, indent + 2, item);
      }
      if (block.empty()) {
        out.append(static_cast<size_t>(indent), ' ');
        out += IdlStruct<E> ? "- {}\n" : "- []\n";
      } else {
        block.replace(static_cast<size_t>(indent), 2, "- ");
        out += block;
      }
    }
  }
  if (shown < n) {
    out.append(static_cast<size_t>(indent), ' ');
    out += "- ... (" + std::to_string(n) + " items)\n";
  }
}

// The rest of a "key:" line for a list: " []" or a newline and the items at 'indent'.
template <class E>
void yaml_list(std::string& out, int indent, const E* items, size_t n) {
  if (n == 0) {
    out += " []\n";
  } else {
    out += '\n';
    yaml_list_items(out, indent, items, n);
  }
}

template <class T>
void yaml_field(std::string& out, int indent, std::string_view key, const T& v) {
  out.append(static_cast<size_t>(indent), ' ');
  out += key;
  out += ':';
  if constexpr (kIsYamlScalar<T>) {
    out += ' ';
    yaml_scalar(out, v);
    out += '\n';
  } else if constexpr (IdlSequence<T>) {
    yaml_list(out, indent, v._buffer, v._length);
  } else if constexpr (std::is_array_v<T>) {
    yaml_list(out, indent, &v[0], std::extent_v<T>);
  } else {
    static_assert(IdlStruct<T>, "not an airpath_msgs field type");
    std::string block;
    yaml_struct_fields(block, indent + 2, v);
    out += block.empty() ? " {}\n" : "\n" + block;
  }
}

template <class T>
void yaml_struct_fields(std::string& out, int indent, const T& s) {
  StructTraits<T>::for_each_field(
      s, [&](const char* name, const auto& field) { yaml_field(out, indent, name, field); });
}

}  // namespace internal

/// Prints 'sample' to 'os' as a YAML block, as `ros2 topic echo` does: one "field: value" line
/// per field, nested structs indented by 2, sequences and arrays as "- item" lists, enums by
/// enumerator name, strings quoted when YAML needs it. Primitive sequences longer than 32 items
/// show the first 32 and then "- ... (N items)".
template <IdlStruct T>
void to_yaml(const T& sample, std::ostream& os) {
  std::string out;
  internal::yaml_struct_fields(out, 0, sample);
  os << out;
}

/// to_yaml(sample, os) as a string.
template <IdlStruct T>
std::string to_yaml(const T& sample) {
  std::string out;
  internal::yaml_struct_fields(out, 0, sample);
  return out;
}

/// The TypeInfo of topic type 'T', as all_types() holds it.
template <TopicType T>
TypeInfo make_type_info() noexcept {
  return TypeInfo{
      TypeSupport<T>::kTypeName, TypeSupport<T>::descriptor(), sizeof(T),
      [](const void* sample, std::ostream& os) { to_yaml(*static_cast<const T*>(sample), os); }};
}

}  // namespace airpath::msg

#endif  // AIRPATH_MSGS__REFLECTION_HPP_
