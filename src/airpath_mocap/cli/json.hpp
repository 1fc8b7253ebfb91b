// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_MOCAP__CLI__JSON_HPP_
#define AIRPATH_MOCAP__CLI__JSON_HPP_

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace airpath::mocap::cli {

/// A small streaming JSON writer (two-space indentation). Floats are printed in their shortest
/// round-trip form, so a float32 from the wire reads back to the same value.
class Json {
 public:
  explicit Json(std::ostream& os) : os_(os) {}

  Json& begin_object() { return open('{'); }
  Json& end_object() { return close('}'); }
  Json& begin_array() { return open('['); }
  Json& end_array() { return close(']'); }

  Json& key(std::string_view k) {
    separate();
    string(k);
    os_ << ": ";
    after_key_ = true;
    return *this;
  }

  Json& value(std::string_view s) {
    separate();
    string(s);
    return *this;
  }
  Json& value(const char* s) { return value(std::string_view(s)); }
  Json& value(const std::string& s) { return value(std::string_view(s)); }
  Json& value(bool b) {
    separate();
    os_ << (b ? "true" : "false");
    return *this;
  }
  Json& value(std::nullptr_t) {
    separate();
    os_ << "null";
    return *this;
  }
  template <class T>
  Json& value(T v) requires std::is_arithmetic_v<T> {
    separate();
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) {
        os_ << "null";
        return *this;
      }
    }
    std::array<char, 64> buf{};
    std::to_chars_result r{};
    if constexpr (std::is_floating_point_v<T>) {
      // Shortest round-trip digits; fixed notation in the range people read (0.0003, not 3e-04).
      const T a = std::abs(v);
      const bool fixed = a == T(0) || (a >= T(1e-5) && a < T(1e15));
      r = fixed ? std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed)
                : std::to_chars(buf.data(), buf.data() + buf.size(), v);
    } else {
      r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    }
    os_.write(buf.data(), r.ptr - buf.data());
    return *this;
  }
  template <class T, size_t N>
  Json& value(const std::array<T, N>& a) {
    begin_array();
    inline_ = true;
    for (const T& v : a) {
      value(v);
    }
    inline_ = false;
    return end_array_inline();
  }
  template <class K, class V>
  Json& field(const K& k, const V& v) {
    key(k);
    return value(v);
  }
  void finish() { os_ << '\n'; }

 private:
  Json& open(char c) {
    separate();
    os_ << c;
    first_.push_back(true);
    return *this;
  }
  Json& close(char c) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) {
      newline();
    }
    os_ << c;
    return *this;
  }
  Json& end_array_inline() {
    first_.pop_back();
    os_ << ']';
    return *this;
  }
  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (first_.empty()) {
      return;
    }
    const bool first = first_.back();
    first_.back() = false;
    if (!first) {
      os_ << ',';
    }
    if (inline_) {
      if (!first) {
        os_ << ' ';
      }
      return;
    }
    newline();
  }
  void newline() {
    os_ << '\n';
    for (size_t i = 0; i < first_.size(); ++i) {
      os_ << "  ";
    }
  }
  void string(std::string_view s) {
    os_ << '"';
    for (const char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      if (c == '"' || c == '\\') {
        os_ << '\\' << ch;
      } else if (c < 0x20) {
        const char* hex = "0123456789abcdef";
        os_ << "\\u00" << hex[c >> 4] << hex[c & 0xF];
      } else {
        os_ << ch;
      }
    }
    os_ << '"';
  }

  std::ostream& os_;
  std::vector<bool> first_;
  bool after_key_ = false;
  bool inline_ = false;
};

}  // namespace airpath::mocap::cli

#endif  // AIRPATH_MOCAP__CLI__JSON_HPP_
