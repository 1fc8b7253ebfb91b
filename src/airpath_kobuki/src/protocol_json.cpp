// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_kobuki/protocol_json.hpp"

#include <cstdio>
#include <string_view>

namespace airpath::kobuki {
namespace {

/// Builds a JSON object of numbers, strings and nested objects (keys are ours: no escaping).
class Object {
 public:
  Object& num(std::string_view key, long long v) { return raw(key, std::to_string(v)); }
  Object& real(std::string_view key, double v, int decimals) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return raw(key, buf);
  }
  Object& str(std::string_view key, const std::string& v) { return raw(key, "\"" + v + "\""); }
  Object& obj(std::string_view key, const Object& v) { return raw(key, v.text()); }
  Object& raw(std::string_view key, const std::string& json) {
    body_ += body_.empty() ? "" : ", ";
    body_ += "\"";
    body_ += key;
    body_ += "\": ";
    body_ += json;
    return *this;
  }
  bool empty() const { return body_.empty(); }
  std::string text() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

template <class Seq>
std::string array(const Seq& values) {
  std::string out = "[";
  for (const auto& v : values) {
    out += (out.size() > 1 ? ", " : "") + std::to_string(v);
  }
  return out + "]";
}

Object version(const Version& v) {
  Object o;
  o.num("major", v.major).num("minor", v.minor).num("patch", v.patch).str("text", v.to_string());
  return o;
}

}  // namespace

std::string to_json(const Feedback& f) {
  Object o;
  if (f.basic) {
    const BasicSensorData& b = *f.basic;
    Object j;
    j.num("timestamp_ms", b.timestamp_ms)
      .num("bumper", b.bumper)
      .num("wheel_drop", b.wheel_drop)
      .num("cliff", b.cliff)
      .num("left_encoder", b.left_encoder)
      .num("right_encoder", b.right_encoder)
      .num("left_pwm", b.left_pwm)
      .num("right_pwm", b.right_pwm)
      .num("buttons", b.buttons)
      .num("charger", b.charger)
      .real("battery_v", b.battery_dv / 10.0, 1)
      .num("overcurrent", b.overcurrent);
    o.obj("basic_sensor", j);
  }
  if (f.docking_ir) {
    Object j;
    j.num("right", f.docking_ir->right).num("central", f.docking_ir->central)
      .num("left", f.docking_ir->left);
    o.obj("docking_ir", j);
  }
  if (f.inertial) {
    Object j;
    j.real("angle_deg", f.inertial->angle_cdeg / 100.0, 2)
      .real("angle_rate_deg_s", f.inertial->angle_rate_cdeg_s / 100.0, 2);
    o.obj("inertial", j);
  }
  if (f.cliff) {
    Object j;
    j.num("right", f.cliff->right).num("central", f.cliff->central).num("left", f.cliff->left);
    o.obj("cliff", j);
  }
  if (f.current) {
    Object j;
    j.num("left_ma", 10 * f.current->left_10ma).num("right_ma", 10 * f.current->right_10ma);
    o.obj("current", j);
  }
  if (f.hardware_version) {
    o.obj("hardware_version", version(*f.hardware_version));
  }
  if (f.firmware_version) {
    o.obj("firmware_version", version(*f.firmware_version));
  }
  if (f.raw_gyro) {
    std::string samples = "[";
    for (size_t i = 0; i < f.raw_gyro->count; ++i) {
      samples += (i ? ", " : "") + array(f.raw_gyro->samples[i]);
    }
    Object j;
    j.num("frame_id", f.raw_gyro->frame_id).raw("samples", samples + "]");
    o.obj("raw_gyro", j);
  }
  if (f.gpi) {
    Object j;
    j.num("digital_in", f.gpi->digital_in).raw("analog", array(f.gpi->analog));
    o.obj("general_purpose_input", j);
  }
  if (f.unique_id) {
    Object j;
    j.num("udid0", f.unique_id->udid0).num("udid1", f.unique_id->udid1)
      .num("udid2", f.unique_id->udid2).str("text", f.unique_id->to_string());
    o.obj("unique_id", j);
  }
  if (f.controller_info) {
    Object j;
    j.num("type", f.controller_info->type).num("p_x1000", f.controller_info->p_x1000)
      .num("i_x1000", f.controller_info->i_x1000).num("d_x1000", f.controller_info->d_x1000);
    o.obj("controller_info", j);
  }
  if (!f.unknown.empty()) {
    std::string list = "[";
    for (size_t i = 0; i < f.unknown.size(); ++i) {
      Object j;
      j.num("id", f.unknown[i].id).num("length", f.unknown[i].length);
      list += (i ? ", " : "") + j.text();
    }
    o.raw("unknown", list + "]");
  }
  return o.text();
}

std::string to_json(const std::vector<Command>& commands) {
  Object o;
  struct Visitor {
    Object& o;
    void operator()(const BaseControl& c) const {
      const WheelSpeedsMm w = firmware_wheel_speeds(c);
      Object j;
      j.num("speed_mm_s", c.speed_mm_s).num("radius_mm", c.radius_mm)
        .num("left_mm_s", w.left_mm_s).num("right_mm_s", w.right_mm_s);
      o.obj("base_control", j);
    }
    void operator()(const Sound& c) const {
      Object j;
      j.num("note", c.note).num("duration_ms", c.duration_ms);
      o.obj("sound", j);
    }
    void operator()(const SoundSequence& c) const {
      Object j;
      j.num("sequence", c.sequence);
      o.obj("sound_sequence", j);
    }
    void operator()(const RequestExtra& c) const {
      Object j;
      j.num("flags", c.flags);
      o.obj("request_extra", j);
    }
    void operator()(const GeneralPurposeOutput& c) const {
      Object j;
      j.num("bits", c.bits);
      o.obj("general_purpose_output", j);
    }
    void operator()(const SetControllerGain& c) const {
      Object j;
      j.num("type", c.type).num("p_x1000", c.p_x1000).num("i_x1000", c.i_x1000)
        .num("d_x1000", c.d_x1000);
      o.obj("set_controller_gain", j);
    }
    void operator()(const GetControllerGain&) const { o.obj("get_controller_gain", Object{}); }
  };
  for (const Command& c : commands) {
    std::visit(Visitor{o}, c);
  }
  return o.text();
}

std::string to_json(const ErrorCounts& c) {
  Object j;
  j.num("packets", static_cast<long long>(c.packets))
    .num("discarded_bytes", static_cast<long long>(c.discarded_bytes))
    .num("checksum_errors", static_cast<long long>(c.checksum_errors))
    .num("bad_length", static_cast<long long>(c.bad_length))
    .num("unknown_subpayloads", static_cast<long long>(c.unknown_subpayloads))
    .num("malformed_subpayloads", static_cast<long long>(c.malformed_subpayloads))
    .num("truncated_subpayloads", static_cast<long long>(c.truncated_subpayloads));
  Object o;
  o.obj("errors", j);
  return o.text();
}

}  // namespace airpath::kobuki
