// Copyright 2026 airpath developers. Apache-2.0.
#include "diagnostics.hpp"

#include <cstdio>

#include "airpath_mocap/udp.hpp"

namespace airpath::mocap::internal {

std::string DiagnosticValues::format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

DiagnosticsPublisher::DiagnosticsPublisher(core::Context& ctx)
: ctx_(ctx), writer_(ctx.create_writer<msg::Diagnostics>("diagnostics", "state")) {}

void DiagnosticsPublisher::publish(msg::DiagnosticLevel level, const std::string& message,
                                   const DiagnosticValues& v) {
  std::vector<msg::KeyValue> kv;
  kv.reserve(v.items().size());
  for (const auto& [key, value] : v.items()) {
    kv.push_back({const_cast<char*>(key.c_str()), const_cast<char*>(value.c_str())});
  }
  msg::Diagnostics d{};
  d.header.stamp_ns = ctx_.clock().now_ns();
  d.header.frame_id = const_cast<char*>("");
  d.name = const_cast<char*>(ctx_.name().c_str());
  d.level = level;
  d.message = const_cast<char*>(message.c_str());
  d.values._buffer = kv.data();
  d.values._length = static_cast<uint32_t>(kv.size());
  d.values._maximum = static_cast<uint32_t>(kv.size());
  d.values._release = false;
  writer_->write(d);
}

uint32_t ipv4_param(const std::string& text, const char* param) {
  const auto a = parse_ipv4(text);
  if (!a) {
    throw core::ConfigError(std::string("parameter '") + param + "': '" + text +
                            "' is not a dotted IPv4 address such as 127.0.0.1");
  }
  return *a;
}

}  // namespace airpath::mocap::internal
