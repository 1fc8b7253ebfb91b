// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_MOCAP__DIAGNOSTICS_HPP_
#define AIRPATH_MOCAP__DIAGNOSTICS_HPP_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "airpath_core/component.hpp"

namespace airpath::mocap::internal {

/// Key/value pairs of one Diagnostics report, in the order they were added.
class DiagnosticValues {
 public:
  template <class T>
  DiagnosticValues& add(std::string key, const T& value) {
    if constexpr (std::is_convertible_v<T, std::string>) {
      values_.emplace_back(std::move(key), std::string(value));
    } else if constexpr (std::is_same_v<T, bool>) {
      values_.emplace_back(std::move(key), value ? "true" : "false");
    } else if constexpr (std::is_floating_point_v<T>) {
      values_.emplace_back(std::move(key), format(static_cast<double>(value)));
    } else {
      values_.emplace_back(std::move(key), std::to_string(value));
    }
    return *this;
  }
  const std::vector<std::pair<std::string, std::string>>& items() const { return values_; }

 private:
  static std::string format(double v);
  std::vector<std::pair<std::string, std::string>> values_;
};

/// Publishes the component's Diagnostics on `diagnostics` (profile `state`, keyed by name).
class DiagnosticsPublisher {
 public:
  explicit DiagnosticsPublisher(core::Context& ctx);
  void publish(msg::DiagnosticLevel level, const std::string& message, const DiagnosticValues& v);

 private:
  core::Context& ctx_;
  std::unique_ptr<core::Writer<msg::Diagnostics>> writer_;
};

/// Parses a dotted IPv4 parameter; throws ConfigError naming 'param'.
uint32_t ipv4_param(const std::string& text, const char* param);

}  // namespace airpath::mocap::internal

#endif  // AIRPATH_MOCAP__DIAGNOSTICS_HPP_
