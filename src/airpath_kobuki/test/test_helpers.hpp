// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_KOBUKI__TEST_HELPERS_HPP_
#define AIRPATH_KOBUKI__TEST_HELPERS_HPP_

#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "airpath_kobuki/protocol_core.hpp"

namespace airpath::kobuki::test {

/// "AA 55 06" -> bytes.
inline std::vector<uint8_t> bytes(const std::string& hex) {
  std::vector<uint8_t> out;
  std::istringstream in(hex);
  std::string b;
  while (in >> b) {
    out.push_back(static_cast<uint8_t>(std::stoul(b, nullptr, 16)));
  }
  return out;
}

/// bytes -> "AA 55 06".
inline std::string hex(const std::vector<uint8_t>& v) {
  std::string out;
  char buf[4];
  for (size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%02X", v[i]);
    out += (i ? " " : "") + std::string(buf);
  }
  return out;
}

/// A feedback packet as the robot streams it (IDs 1, 3, 4, 5, 6, 13 with 2 samples, 16).
inline Feedback streamed_feedback(uint16_t stamp_ms, uint16_t left, uint16_t right,
                                  int16_t angle_cdeg = 0) {
  Feedback f;
  BasicSensorData b;
  b.timestamp_ms = stamp_ms;
  b.left_encoder = left;
  b.right_encoder = right;
  b.battery_dv = 162;
  f.basic = b;
  f.docking_ir = DockingIr{};
  Inertial i;
  i.angle_cdeg = angle_cdeg;
  f.inertial = i;
  f.cliff = CliffPsd{1800, 1800, 1800};
  f.current = Current{8, 8};
  RawGyro g;
  g.count = 2;
  f.raw_gyro = g;
  f.gpi = GeneralPurposeInput{};
  return f;
}

}  // namespace airpath::kobuki::test

#endif  // AIRPATH_KOBUKI__TEST_HELPERS_HPP_
