// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_VISION__DIAGNOSTICS_HPP_
#define AIRPATH_VISION__DIAGNOSTICS_HPP_

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "airpath_core/component.hpp"

namespace airpath::vision::internal {

using KeyValues = std::vector<std::pair<std::string, std::string>>;

/// Publishes one Diagnostics sample for the component instance of 'ctx' (keyed by its name).
inline void publish_diagnostics(core::Writer<msg::Diagnostics>& writer, const core::Context& ctx,
                                msg::DiagnosticLevel level, const std::string& message,
                                const KeyValues& values) {
  std::vector<msg::KeyValue> kv;
  kv.reserve(values.size());
  for (const auto& [k, v] : values) {
    kv.push_back({const_cast<char*>(k.c_str()), const_cast<char*>(v.c_str())});
  }
  msg::Diagnostics d{};
  d.header.stamp_ns = ctx.clock().now_ns();
  d.header.frame_id = const_cast<char*>("");
  d.name = const_cast<char*>(ctx.name().c_str());
  d.level = level;
  d.message = const_cast<char*>(message.c_str());
  d.values._buffer = kv.data();
  d.values._length = static_cast<uint32_t>(kv.size());
  d.values._maximum = static_cast<uint32_t>(kv.size());
  d.values._release = false;
  writer.write(d);
}

/// Fixed-point text of 'v' with 'digits' decimals.
inline std::string fixed(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace airpath::vision::internal

#endif  // AIRPATH_VISION__DIAGNOSTICS_HPP_
