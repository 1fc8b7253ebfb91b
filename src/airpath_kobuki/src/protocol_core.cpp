// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_kobuki/protocol_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace airpath::kobuki {
namespace {

// ---- little-endian writing and reading ----

void put_u8(std::vector<uint8_t>& out, uint8_t v) { out.push_back(v); }
void put_u16(std::vector<uint8_t>& out, uint16_t v) {
  out.push_back(static_cast<uint8_t>(v & 0xFF));
  out.push_back(static_cast<uint8_t>(v >> 8));
}
void put_s16(std::vector<uint8_t>& out, int16_t v) { put_u16(out, static_cast<uint16_t>(v)); }
void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) {
    out.push_back(static_cast<uint8_t>((v >> shift) & 0xFF));
  }
}

/// Reads little-endian fields from one sub-payload's data (bounds checked by the caller).
class Cursor {
 public:
  explicit Cursor(std::span<const uint8_t> data) : data_(data) {}
  uint8_t u8() { return data_[pos_++]; }
  int8_t s8() { return static_cast<int8_t>(u8()); }
  uint16_t u16() {
    const uint16_t lo = u8();
    const uint16_t hi = u8();
    return static_cast<uint16_t>(lo | (hi << 8));
  }
  int16_t s16() { return static_cast<int16_t>(u16()); }
  uint32_t u32() {
    uint32_t v = 0;
    for (int shift = 0; shift < 32; shift += 8) {
      v |= static_cast<uint32_t>(u8()) << shift;
    }
    return v;
  }

 private:
  std::span<const uint8_t> data_;
  size_t pos_ = 0;
};

void begin(std::vector<uint8_t>& out, uint8_t id, uint8_t length) {
  out.push_back(id);
  out.push_back(length);
}

template <class E>
uint8_t id_of(E e) {
  return static_cast<uint8_t>(e);
}

/// Walks the sub-payloads of 'payload', calling 'parse(id, data)' for each complete one;
/// parse returns false for an unknown id and throws nothing. Counts truncation.
template <class F>
bool walk(std::span<const uint8_t> payload, ErrorCounts& counts, F&& parse) {
  bool clean = true;
  size_t pos = 0;
  while (pos < payload.size()) {
    if (payload.size() - pos < 2) {
      // A lone ID byte without its length.
      ++counts.truncated_subpayloads;
      return false;
    }
    const uint8_t id = payload[pos];
    const uint8_t length = payload[pos + 1];
    pos += 2;
    if (length > payload.size() - pos) {
      // "malformed sub-payload detected" in kobuki_core: the length runs past the payload.
      ++counts.truncated_subpayloads;
      return false;
    }
    if (!parse(id, payload.subspan(pos, length))) {
      clean = false;
    }
    pos += length;
  }
  return clean;
}

/// Checks a fixed length; counts a mismatch.
bool expect_length(std::span<const uint8_t> data, size_t length, ErrorCounts& counts) {
  if (data.size() != length) {
    ++counts.malformed_subpayloads;
    return false;
  }
  return true;
}

Version decode_version(std::span<const uint8_t> data) {
  Cursor c(data);
  Version v;
  if (data.size() == 2) {
    // Old firmware: a decimal u16, 104 -> 1.0.4 and 10100 -> 1.1.0 (kobuki.md §3).
    const unsigned raw = c.u16();
    v.legacy = true;
    if (raw >= 10000) {
      v.major = static_cast<uint8_t>(raw / 10000);
      v.minor = static_cast<uint8_t>(raw / 100 % 100);
      v.patch = static_cast<uint8_t>(raw % 100);
    } else if (raw == 123) {
      // Factory firmware reported 123 for 1.0.0.
      v.major = 1;
    } else {
      v.major = static_cast<uint8_t>(raw / 100);
      v.minor = static_cast<uint8_t>(raw / 10 % 10);
      v.patch = static_cast<uint8_t>(raw % 10);
    }
    return v;
  }
  v.patch = c.u8();
  v.minor = c.u8();
  v.major = c.u8();
  return v;
}

}  // namespace

uint16_t Sound::note_for(double frequency_hz) {
  const double note = 1.0 / (frequency_hz * 2.75e-6);
  return static_cast<uint16_t>(std::clamp(note, 0.0, 65535.0));
}

void append_command(std::vector<uint8_t>& out, const Command& command) {
  struct Visitor {
    std::vector<uint8_t>& out;
    void operator()(const BaseControl& c) const {
      begin(out, id_of(CommandId::kBaseControl), 4);
      put_s16(out, c.speed_mm_s);
      put_s16(out, c.radius_mm);
    }
    void operator()(const Sound& c) const {
      begin(out, id_of(CommandId::kSound), 3);
      put_u16(out, c.note);
      put_u8(out, c.duration_ms);
    }
    void operator()(const SoundSequence& c) const {
      begin(out, id_of(CommandId::kSoundSequence), 1);
      put_u8(out, c.sequence);
    }
    void operator()(const RequestExtra& c) const {
      begin(out, id_of(CommandId::kRequestExtra), 2);
      put_u16(out, c.flags);
    }
    void operator()(const GeneralPurposeOutput& c) const {
      begin(out, id_of(CommandId::kGeneralPurposeOutput), 2);
      put_u16(out, c.bits);
    }
    void operator()(const SetControllerGain& c) const {
      begin(out, id_of(CommandId::kSetControllerGain), 13);
      put_u8(out, c.type);
      put_u32(out, c.p_x1000);
      put_u32(out, c.i_x1000);
      put_u32(out, c.d_x1000);
    }
    void operator()(const GetControllerGain&) const {
      begin(out, id_of(CommandId::kGetControllerGain), 1);
      put_u8(out, 0);  // unused
    }
  };
  std::visit(Visitor{out}, command);
}

std::vector<uint8_t> frame_packet(std::span<const uint8_t> payload) {
  if (payload.empty() || payload.size() > kMaxPayload) {
    throw std::invalid_argument("Kobuki payload must be 1..255 bytes, got " +
                                std::to_string(payload.size()));
  }
  std::vector<uint8_t> packet;
  packet.reserve(payload.size() + 4);
  packet.push_back(kHeader0);
  packet.push_back(kHeader1);
  packet.push_back(static_cast<uint8_t>(payload.size()));
  packet.insert(packet.end(), payload.begin(), payload.end());
  uint8_t cs = 0;
  for (size_t i = 2; i < packet.size(); ++i) {
    cs ^= packet[i];
  }
  packet.push_back(cs);
  return packet;
}

std::vector<uint8_t> encode_command(const Command& command) {
  std::vector<uint8_t> payload;
  append_command(payload, command);
  return frame_packet(payload);
}

BaseControl base_control_from_velocity(double v_m_s, double w_rad_s) {
  if (!std::isfinite(v_m_s) || !std::isfinite(w_rad_s)) {
    return {};
  }
  // kobuki_core DiffDrive::velocityCommands, in doubles with b = 0.23 m and eps = 1e-4.
  constexpr double kEpsilon = 1e-4;
  double speed = 0.0;
  double radius = 0.0;
  if (std::abs(w_rad_s) < kEpsilon) {
    speed = 1000.0 * v_m_s;
  } else {
    radius = 1000.0 * v_m_s / w_rad_s;
    if (std::abs(v_m_s) < kEpsilon || std::abs(radius) <= 1.0) {
      // Spin in place; the sign of speed carries the direction, radius -1 is never sent.
      speed = 1000.0 * kWheelBaseM * w_rad_s / 2.0;
      radius = 1.0;
    } else if (radius > 0.0) {
      speed = (radius + 1000.0 * kWheelBaseM / 2.0) * w_rad_s;
    } else {
      speed = (radius - 1000.0 * kWheelBaseM / 2.0) * w_rad_s;
    }
  }
  auto to_int16 = [](double x) {
    // Saturate, then truncate toward zero (no rounding), as kobuki_core does.
    return static_cast<int16_t>(std::trunc(std::clamp(x, -32768.0, 32767.0)));
  };
  return {to_int16(speed), to_int16(radius)};
}

WheelSpeedsMm firmware_wheel_speeds(const BaseControl& command) {
  const int speed = command.speed_mm_s;
  const int radius = command.radius_mm;
  if (radius == 0) {
    return {speed, speed};
  }
  if (radius == 1) {
    return {-speed, speed};
  }
  if (radius == -1) {
    return {speed, -speed};
  }
  const int r = std::abs(radius);
  // C integer division, as in kobuki_core's model of the firmware.
  const int inner = speed * (r - kHalfWheelBaseMm) / (r + kHalfWheelBaseMm);
  return radius > 0 ? WheelSpeedsMm{inner, speed} : WheelSpeedsMm{speed, inner};
}

std::string Version::to_string() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

std::optional<Version> Version::parse(const std::string& text) {
  unsigned a = 0, b = 0, c = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%u.%u.%u%c", &a, &b, &c, &tail) != 3 || a > 255 || b > 255 ||
      c > 255) {
    return std::nullopt;
  }
  return Version{static_cast<uint8_t>(a), static_cast<uint8_t>(b), static_cast<uint8_t>(c), false};
}

std::string UniqueId::to_string() const {
  return std::to_string(udid0) + "-" + std::to_string(udid1) + "-" + std::to_string(udid2);
}

bool RawGyro::operator==(const RawGyro& o) const {
  return frame_id == o.frame_id && count == o.count &&
         std::equal(samples.begin(), samples.begin() + count, o.samples.begin());
}

void append_feedback(std::vector<uint8_t>& out, const Feedback& f) {
  if (f.basic) {
    const BasicSensorData& b = *f.basic;
    begin(out, id_of(FeedbackId::kBasicSensorData), 15);
    put_u16(out, b.timestamp_ms);
    put_u8(out, b.bumper);
    put_u8(out, b.wheel_drop);
    put_u8(out, b.cliff);
    put_u16(out, b.left_encoder);
    put_u16(out, b.right_encoder);
    put_u8(out, static_cast<uint8_t>(b.left_pwm));
    put_u8(out, static_cast<uint8_t>(b.right_pwm));
    put_u8(out, b.buttons);
    put_u8(out, b.charger);
    put_u8(out, b.battery_dv);
    put_u8(out, b.overcurrent);
  }
  if (f.docking_ir) {
    begin(out, id_of(FeedbackId::kDockingIr), 3);
    put_u8(out, f.docking_ir->right);
    put_u8(out, f.docking_ir->central);
    put_u8(out, f.docking_ir->left);
  }
  if (f.inertial) {
    begin(out, id_of(FeedbackId::kInertial), 7);
    put_s16(out, f.inertial->angle_cdeg);
    put_s16(out, f.inertial->angle_rate_cdeg_s);
    for (uint8_t u : f.inertial->unused) {
      put_u8(out, u);
    }
  }
  if (f.cliff) {
    begin(out, id_of(FeedbackId::kCliff), 6);
    put_u16(out, f.cliff->right);
    put_u16(out, f.cliff->central);
    put_u16(out, f.cliff->left);
  }
  if (f.current) {
    begin(out, id_of(FeedbackId::kCurrent), 2);
    put_u8(out, f.current->left_10ma);
    put_u8(out, f.current->right_10ma);
  }
  if (f.raw_gyro) {
    const RawGyro& g = *f.raw_gyro;
    const uint8_t n = static_cast<uint8_t>(std::min<size_t>(g.count, RawGyro::kMaxSamples));
    begin(out, id_of(FeedbackId::kRawGyro), static_cast<uint8_t>(2 + 6 * n));
    put_u8(out, g.frame_id);
    put_u8(out, static_cast<uint8_t>(3 * n));
    for (size_t i = 0; i < n; ++i) {
      for (int16_t axis : g.samples[i]) {
        put_s16(out, axis);
      }
    }
  }
  if (f.gpi) {
    begin(out, id_of(FeedbackId::kGeneralPurposeInput), 16);
    put_u16(out, f.gpi->digital_in);
    for (uint16_t a : f.gpi->analog) {
      put_u16(out, a);
    }
    for (uint16_t u : f.gpi->unused) {
      put_u16(out, u);
    }
  }
  auto version = [&](FeedbackId id, const Version& v) {
    begin(out, id_of(id), 4);
    put_u8(out, v.patch);
    put_u8(out, v.minor);
    put_u8(out, v.major);
    put_u8(out, 0);
  };
  if (f.hardware_version) {
    version(FeedbackId::kHardwareVersion, *f.hardware_version);
  }
  if (f.firmware_version) {
    version(FeedbackId::kFirmwareVersion, *f.firmware_version);
  }
  if (f.unique_id) {
    begin(out, id_of(FeedbackId::kUniqueId), 12);
    put_u32(out, f.unique_id->udid0);
    put_u32(out, f.unique_id->udid1);
    put_u32(out, f.unique_id->udid2);
  }
  if (f.controller_info) {
    begin(out, id_of(FeedbackId::kControllerInfo), 13);
    put_u8(out, f.controller_info->type);
    put_u32(out, f.controller_info->p_x1000);
    put_u32(out, f.controller_info->i_x1000);
    put_u32(out, f.controller_info->d_x1000);
  }
}

std::vector<uint8_t> encode_feedback(const Feedback& feedback) {
  std::vector<uint8_t> payload;
  payload.reserve(96);
  append_feedback(payload, feedback);
  return frame_packet(payload);
}

uint64_t ErrorCounts::errors() const {
  return discarded_bytes + checksum_errors + bad_length + unknown_subpayloads +
         malformed_subpayloads + truncated_subpayloads;
}

bool decode_feedback(std::span<const uint8_t> payload, Feedback& out, ErrorCounts& counts) {
  return walk(payload, counts, [&](uint8_t id, std::span<const uint8_t> data) {
    Cursor c(data);
    switch (static_cast<FeedbackId>(id)) {
      case FeedbackId::kBasicSensorData: {
        if (!expect_length(data, 15, counts)) return false;
        BasicSensorData b;
        b.timestamp_ms = c.u16();
        b.bumper = c.u8();
        b.wheel_drop = c.u8();
        b.cliff = c.u8();
        b.left_encoder = c.u16();
        b.right_encoder = c.u16();
        b.left_pwm = c.s8();
        b.right_pwm = c.s8();
        b.buttons = c.u8();
        b.charger = c.u8();
        b.battery_dv = c.u8();
        b.overcurrent = c.u8();
        out.basic = b;
        return true;
      }
      case FeedbackId::kDockingIr: {
        if (!expect_length(data, 3, counts)) return false;
        DockingIr d;
        d.right = c.u8();
        d.central = c.u8();
        d.left = c.u8();
        out.docking_ir = d;
        return true;
      }
      case FeedbackId::kInertial: {
        if (!expect_length(data, 7, counts)) return false;
        Inertial i;
        i.angle_cdeg = c.s16();
        i.angle_rate_cdeg_s = c.s16();
        for (auto& u : i.unused) u = c.u8();
        out.inertial = i;
        return true;
      }
      case FeedbackId::kCliff: {
        if (!expect_length(data, 6, counts)) return false;
        CliffPsd p;
        p.right = c.u16();
        p.central = c.u16();
        p.left = c.u16();
        out.cliff = p;
        return true;
      }
      case FeedbackId::kCurrent: {
        if (!expect_length(data, 2, counts)) return false;
        Current cur;
        cur.left_10ma = c.u8();
        cur.right_10ma = c.u8();
        out.current = cur;
        return true;
      }
      case FeedbackId::kHardwareVersion:
      case FeedbackId::kFirmwareVersion: {
        // kobuki_core accepts the old 2-byte and the current 4-byte form.
        if (data.size() != 2 && data.size() != 4) {
          ++counts.malformed_subpayloads;
          return false;
        }
        (id == id_of(FeedbackId::kHardwareVersion) ? out.hardware_version
                                                   : out.firmware_version) = decode_version(data);
        return true;
      }
      case FeedbackId::kRawGyro: {
        // L = 2 + 6N with n = 3N values, at most 24 values (kobuki_core).
        if (data.size() < 2) {
          ++counts.malformed_subpayloads;
          return false;
        }
        const size_t values = data[1];
        if (values % 3 != 0 || values > 3 * RawGyro::kMaxSamples ||
            data.size() != 2 + 2 * values) {
          ++counts.malformed_subpayloads;
          return false;
        }
        RawGyro g;
        g.frame_id = c.u8();
        g.count = static_cast<uint8_t>(c.u8() / 3);
        for (size_t s = 0; s < g.count; ++s) {
          for (auto& axis : g.samples[s]) axis = c.s16();
        }
        out.raw_gyro = g;
        return true;
      }
      case FeedbackId::kGeneralPurposeInput: {
        if (!expect_length(data, 16, counts)) return false;
        GeneralPurposeInput g;
        g.digital_in = c.u16();
        for (auto& a : g.analog) a = c.u16();
        for (auto& u : g.unused) u = c.u16();
        out.gpi = g;
        return true;
      }
      case FeedbackId::kUniqueId: {
        if (!expect_length(data, 12, counts)) return false;
        UniqueId u;
        u.udid0 = c.u32();
        u.udid1 = c.u32();
        u.udid2 = c.u32();
        out.unique_id = u;
        return true;
      }
      case FeedbackId::kControllerInfo: {
        if (!expect_length(data, 13, counts)) return false;
        ControllerInfo ci;
        ci.type = c.u8();
        ci.p_x1000 = c.u32();
        ci.i_x1000 = c.u32();
        ci.d_x1000 = c.u32();
        out.controller_info = ci;
        return true;
      }
    }
    // Newer firmware may add sub-payloads: skip them, as kobuki_core does.
    ++counts.unknown_subpayloads;
    out.unknown.push_back({id, static_cast<uint8_t>(data.size())});
    return false;
  });
}

bool decode_commands(std::span<const uint8_t> payload, std::vector<Command>& out,
                     ErrorCounts& counts) {
  return walk(payload, counts, [&](uint8_t id, std::span<const uint8_t> data) {
    Cursor c(data);
    switch (static_cast<CommandId>(id)) {
      case CommandId::kBaseControl: {
        if (!expect_length(data, 4, counts)) return false;
        BaseControl b;
        b.speed_mm_s = c.s16();
        b.radius_mm = c.s16();
        out.emplace_back(b);
        return true;
      }
      case CommandId::kSound: {
        if (!expect_length(data, 3, counts)) return false;
        Sound s;
        s.note = c.u16();
        s.duration_ms = c.u8();
        out.emplace_back(s);
        return true;
      }
      case CommandId::kSoundSequence: {
        if (!expect_length(data, 1, counts)) return false;
        out.emplace_back(SoundSequence{c.u8()});
        return true;
      }
      case CommandId::kRequestExtra: {
        if (!expect_length(data, 2, counts)) return false;
        out.emplace_back(RequestExtra{c.u16()});
        return true;
      }
      case CommandId::kGeneralPurposeOutput: {
        if (!expect_length(data, 2, counts)) return false;
        out.emplace_back(GeneralPurposeOutput{c.u16()});
        return true;
      }
      case CommandId::kSetControllerGain: {
        if (!expect_length(data, 13, counts)) return false;
        SetControllerGain g;
        g.type = c.u8();
        g.p_x1000 = c.u32();
        g.i_x1000 = c.u32();
        g.d_x1000 = c.u32();
        out.emplace_back(g);
        return true;
      }
      case CommandId::kGetControllerGain: {
        if (!expect_length(data, 1, counts)) return false;
        out.emplace_back(GetControllerGain{});
        return true;
      }
    }
    ++counts.unknown_subpayloads;
    return false;
  });
}

size_t PacketFinder::bytes_needed() const noexcept {
  if (buffer_.size() < 3) {
    return 1;  // header bytes and LEN, one at a time
  }
  const size_t total = static_cast<size_t>(buffer_[2]) + 4;
  return total > buffer_.size() ? total - buffer_.size() : 1;
}

PacketFinder::Step PacketFinder::examine(size_t& frame_size) {
  auto drop_front = [this] {
    buffer_.erase(buffer_.begin());
    ++counts_.discarded_bytes;
    return Step::kDropped;
  };
  if (buffer_.empty()) {
    return Step::kNeedMore;
  }
  if (buffer_[0] != kHeader0) {
    return drop_front();
  }
  if (buffer_.size() < 2) {
    return Step::kNeedMore;
  }
  if (buffer_[1] != kHeader1) {
    // Drop only the first byte: in "AA AA 55" the second AA starts the header.
    return drop_front();
  }
  if (buffer_.size() < 3) {
    return Step::kNeedMore;
  }
  const size_t length = buffer_[2];
  if (length < 2) {
    ++counts_.bad_length;
    return drop_front();
  }
  const size_t total = length + 4;
  if (buffer_.size() < total) {
    return Step::kNeedMore;
  }
  uint8_t cs = 0;
  for (size_t i = 2; i < total; ++i) {
    cs ^= buffer_[i];
  }
  if (cs != 0) {
    // Rescan from the byte after this header: the real packet may start inside the frame.
    ++counts_.checksum_errors;
    return drop_front();
  }
  frame_size = total;
  return Step::kPacket;
}

}  // namespace airpath::kobuki
