// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_KOBUKI__PROTOCOL_JSON_HPP_
#define AIRPATH_KOBUKI__PROTOCOL_JSON_HPP_

#include <string>
#include <vector>

#include "airpath_kobuki/protocol_core.hpp"

/// One-line JSON for decoded packets, as `airpath kobuki decode` and `monitor` print them.
namespace airpath::kobuki {

/// {"basic_sensor": {...}, "inertial": {"angle_deg": ..., "angle_rate_deg_s": ...}, ...}: one
/// key per sub-payload present (basic_sensor, docking_ir, inertial, cliff, current,
/// hardware_version, firmware_version, raw_gyro, general_purpose_input, unique_id,
/// controller_info, unknown).
std::string to_json(const Feedback& feedback);

/// {"base_control": {...}} etc., one key per command of one packet, in packet order.
std::string to_json(const std::vector<Command>& commands);

/// {"errors": {"packets": ..., "discarded_bytes": ..., ...}}.
std::string to_json(const ErrorCounts& counts);

}  // namespace airpath::kobuki

#endif  // AIRPATH_KOBUKI__PROTOCOL_JSON_HPP_
