// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_KOBUKI__PROTOCOL_CORE_HPP_
#define AIRPATH_KOBUKI__PROTOCOL_CORE_HPP_

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

/// The Kobuki serial protocol without any I/O: command and feedback sub-payloads, packet
/// framing, an incremental packet finder and the (v, w) <-> (speed, radius) conversions.
///
/// Facts from ../shared/reference/kobuki.md (cited as "kobuki.md §N"); where the official spec
/// and kobuki_core disagree, kobuki_core and real captures win (§7).
namespace airpath::kobuki {

// ---- constants (kobuki.md §1, §4) ----

inline constexpr uint8_t kHeader0 = 0xAA;
inline constexpr uint8_t kHeader1 = 0x55;
/// LEN is one byte: at most 255 payload bytes, 259 bytes on the wire.
inline constexpr size_t kMaxPayload = 255;
inline constexpr size_t kMaxPacket = kMaxPayload + 4;

inline constexpr double kWheelBaseM = 0.230;
/// Radius of the Kobuki's round body (Kobuki user guide, hardware specification: 351.5 mm
/// diameter), for keeping it inside a free area.
inline constexpr double kRobotRadiusM = 0.17575;
inline constexpr double kWheelRadiusM = 0.035;
/// Encoder tick to wheel angle, rad (kobuki_core).
inline constexpr double kTickToRad = 0.002436916871363930187454;
/// Encoder tick to wheel travel, m (8.529e-5 m, i.e. 11724.4 ticks/m).
inline constexpr double kTickToM = kTickToRad * kWheelRadiusM;
inline constexpr double kTicksPerM = 1.0 / kTickToM;
/// Spec sheet limits.
inline constexpr double kMaxSpeedMS = 0.7;
inline constexpr double kMaxYawRateRadS = 3.14159265358979323846;
/// Half the wheelbase in mm as the firmware uses it (integer mm/s arithmetic, §2.2).
inline constexpr int kHalfWheelBaseMm = 115;
/// Raw gyro scale of the L3G4200D, deg/s per digit (§3).
inline constexpr double kRawGyroDegSPerDigit = 0.00875;

// ---- commands, host -> robot (kobuki.md §2; IDs of kobuki_core, see the errata §7) ----

enum class CommandId : uint8_t {
  kBaseControl = 1,
  kSound = 3,
  kSoundSequence = 4,
  kRequestExtra = 9,
  kGeneralPurposeOutput = 12,
  kSetControllerGain = 13,
  kGetControllerGain = 14,
};

/// Drive along an arc: radius 0 = straight, 1 = spin in place (sign of speed = direction),
/// otherwise 'speed_mm_s' is the speed of the outer wheel and a positive radius turns left.
struct BaseControl {
  int16_t speed_mm_s = 0;
  int16_t radius_mm = 0;
  bool operator==(const BaseControl&) const = default;
};

/// A tone: note = 1 / (f * 2.75e-6), duration in ms.
struct Sound {
  uint16_t note = 0;
  uint8_t duration_ms = 0;
  bool operator==(const Sound&) const = default;
  /// The note value for a tone of 'frequency_hz' (440 Hz -> 826).
  static uint16_t note_for(double frequency_hz);
};

/// One of the built-in sound sequences.
struct SoundSequence {
  enum : uint8_t { kOn = 0, kOff = 1, kRecharge = 2, kButton = 3, kError = 4, kCleaningStart = 5,
                   kCleaningEnd = 6 };
  uint8_t sequence = kButton;
  bool operator==(const SoundSequence&) const = default;
};

/// Asks for version and id sub-payloads in the next feedback packet.
struct RequestExtra {
  enum : uint16_t { kHardwareVersion = 0x01, kFirmwareVersion = 0x02, kUniqueId = 0x08 };
  uint16_t flags = kHardwareVersion | kFirmwareVersion | kUniqueId;
  bool operator==(const RequestExtra&) const = default;
};

/// The whole general-purpose output word: digital outputs, power rails and LEDs.
struct GeneralPurposeOutput {
  enum : uint16_t { kPower3V3 = 0x10, kPower5V = 0x20, kPower12V5A = 0x40, kPower12V1A5 = 0x80,
                    kLed1Red = 0x100, kLed1Green = 0x200, kLed2Red = 0x400, kLed2Green = 0x800 };
  /// kobuki_core's start value: every power rail on, LEDs off, outputs low.
  uint16_t bits = 0x00F0;
  bool operator==(const GeneralPurposeOutput&) const = default;
};

/// Wheel PID gains x1000; type 0 restores the factory gains, 1 sets user gains (FW >= 1.2.0).
struct SetControllerGain {
  uint8_t type = 0;
  uint32_t p_x1000 = 100000;
  uint32_t i_x1000 = 100;
  uint32_t d_x1000 = 2000;
  bool operator==(const SetControllerGain&) const = default;
};

/// Asks for a ControllerInfo sub-payload in the next feedback packet.
struct GetControllerGain {
  bool operator==(const GetControllerGain&) const = default;
};

using Command = std::variant<BaseControl, Sound, SoundSequence, RequestExtra,
                             GeneralPurposeOutput, SetControllerGain, GetControllerGain>;

/// Appends the sub-payload of 'command' (ID, length, little-endian data) to 'payload'.
void append_command(std::vector<uint8_t>& payload, const Command& command);

/// Frames 'payload' as AA 55 LEN payload CS (CS = XOR of LEN and the payload).
/// Throws std::invalid_argument if 'payload' is empty or longer than 255 bytes.
std::vector<uint8_t> frame_packet(std::span<const uint8_t> payload);

/// One packet holding the one sub-payload of 'command', as kobuki_core sends them.
std::vector<uint8_t> encode_command(const Command& command);

/// (v, w) -> (speed, radius) exactly as kobuki_core's DiffDrive::velocityCommands (§2.1):
/// straight below 1e-4 rad/s, spin (radius +1, speed = 115 * w) below 1e-4 m/s or for
/// |R| <= 1 mm, otherwise the outer wheel's speed; saturated to int16 and truncated toward
/// zero. Non-finite input gives a stop.
BaseControl base_control_from_velocity(double v_m_s, double w_rad_s);

/// Wheel speeds, mm/s, as the firmware turns a BaseControl into them (integer arithmetic with
/// half wheelbase 115 mm, after kobuki_core's reference model, §2.2).
struct WheelSpeedsMm {
  int left_mm_s = 0;
  int right_mm_s = 0;
  bool operator==(const WheelSpeedsMm&) const = default;
};
WheelSpeedsMm firmware_wheel_speeds(const BaseControl& command);

// ---- feedback, robot -> host (kobuki.md §3) ----

enum class FeedbackId : uint8_t {
  kBasicSensorData = 1,
  kDockingIr = 3,
  kInertial = 4,
  kCliff = 5,
  kCurrent = 6,
  kHardwareVersion = 10,
  kFirmwareVersion = 11,
  kRawGyro = 13,
  kGeneralPurposeInput = 16,
  kUniqueId = 19,
  kControllerInfo = 21,
};

/// Core sensors, streamed every 20 ms.
struct BasicSensorData {
  uint16_t timestamp_ms = 0;   ///< firmware clock, wraps at 65536
  uint8_t bumper = 0;          ///< 0x01 right, 0x02 centre, 0x04 left
  uint8_t wheel_drop = 0;      ///< 0x01 right, 0x02 left
  uint8_t cliff = 0;           ///< 0x01 right, 0x02 centre, 0x04 left
  uint16_t left_encoder = 0;   ///< ticks, counts up driving forward, wraps
  uint16_t right_encoder = 0;
  int8_t left_pwm = 0;         ///< negative backwards
  int8_t right_pwm = 0;
  uint8_t buttons = 0;         ///< 0x01 B0, 0x02 B1, 0x04 B2
  uint8_t charger = 0;         ///< 0 discharging, 2/6 docking charged/charging, 18/22 adapter
  uint8_t battery_dv = 0;      ///< battery voltage, 0.1 V
  uint8_t overcurrent = 0;     ///< 0x01 left, 0x02 right
  bool operator==(const BasicSensorData&) const = default;
};

struct DockingIr {
  uint8_t right = 0, central = 0, left = 0;
  bool operator==(const DockingIr&) const = default;
};

/// The factory-calibrated yaw integrated on the robot, and its rate.
struct Inertial {
  int16_t angle_cdeg = 0;        ///< 0.01 deg
  int16_t angle_rate_cdeg_s = 0; ///< 0.01 deg/s
  std::array<uint8_t, 3> unused{};
  bool operator==(const Inertial&) const = default;
};

/// Cliff PSD sensors, 12-bit ADC counts.
struct CliffPsd {
  uint16_t right = 0, central = 0, left = 0;
  bool operator==(const CliffPsd&) const = default;
};

/// Motor currents, 10 mA units (one byte per motor: errata §7).
struct Current {
  uint8_t left_10ma = 0, right_10ma = 0;
  bool operator==(const Current&) const = default;
};

/// Hardware or firmware version. 'legacy' marks the old 2-byte form (a decimal u16).
struct Version {
  uint8_t major = 0, minor = 0, patch = 0;
  bool legacy = false;
  bool operator==(const Version&) const = default;
  /// "1.2.0".
  std::string to_string() const;
  /// Parses "1.2.0"; nullopt when malformed.
  static std::optional<Version> parse(const std::string& text);
};

struct UniqueId {
  uint32_t udid0 = 0, udid1 = 0, udid2 = 0;
  bool operator==(const UniqueId&) const = default;
  /// "udid0-udid1-udid2" in decimal, as kobuki_core prints it.
  std::string to_string() const;
};

struct ControllerInfo {
  uint8_t type = 0;
  uint32_t p_x1000 = 0, i_x1000 = 0, d_x1000 = 0;
  bool operator==(const ControllerInfo&) const = default;
};

/// Raw 3-axis gyro samples (100 Hz, so 2 or 3 per packet) in sensor axes.
struct RawGyro {
  /// kobuki_core accepts at most 24 values, i.e. 8 samples.
  static constexpr size_t kMaxSamples = 8;
  uint8_t frame_id = 0;
  uint8_t count = 0;
  std::array<std::array<int16_t, 3>, kMaxSamples> samples{};  ///< x, y, z digits
  bool operator==(const RawGyro& o) const;
};

struct GeneralPurposeInput {
  uint16_t digital_in = 0;
  std::array<uint16_t, 4> analog{};
  std::array<uint16_t, 3> unused{};
  bool operator==(const GeneralPurposeInput&) const = default;
};

/// A sub-payload ID the decoder does not know, skipped by its length.
struct UnknownSubpayload {
  uint8_t id = 0;
  uint8_t length = 0;
  bool operator==(const UnknownSubpayload&) const = default;
};

/// Everything one feedback packet carried.
struct Feedback {
  std::optional<BasicSensorData> basic;
  std::optional<DockingIr> docking_ir;
  std::optional<Inertial> inertial;
  std::optional<CliffPsd> cliff;
  std::optional<Current> current;
  std::optional<Version> hardware_version;
  std::optional<Version> firmware_version;
  std::optional<RawGyro> raw_gyro;
  std::optional<GeneralPurposeInput> gpi;
  std::optional<UniqueId> unique_id;
  std::optional<ControllerInfo> controller_info;
  std::vector<UnknownSubpayload> unknown;
  bool operator==(const Feedback&) const = default;
};

/// Appends the sub-payloads present in 'feedback' in the order real packets use (1, 3, 4, 5,
/// 6, 13, 16), then the replies (10, 11, 19, 21). Versions are written in the 4-byte form.
void append_feedback(std::vector<uint8_t>& payload, const Feedback& feedback);

/// One framed packet of append_feedback().
std::vector<uint8_t> encode_feedback(const Feedback& feedback);

// ---- errors and decoding ----

/// Every way a byte stream can be wrong, counted by kind.
struct ErrorCounts {
  uint64_t packets = 0;                ///< valid packets (checksum right)
  uint64_t discarded_bytes = 0;        ///< bytes that ended up in no valid packet
  uint64_t checksum_errors = 0;        ///< framed packets whose XOR failed
  uint64_t bad_length = 0;             ///< headers with LEN 0 or 1 (no room for a sub-payload)
  uint64_t unknown_subpayloads = 0;    ///< IDs this decoder does not know (skipped)
  uint64_t malformed_subpayloads = 0;  ///< known IDs with the wrong length (skipped)
  uint64_t truncated_subpayloads = 0;  ///< a length running past the payload end
  bool operator==(const ErrorCounts&) const = default;
  /// Sum of every error kind (not 'packets').
  uint64_t errors() const;
};

/// Decodes the sub-payloads of one feedback payload into 'out' (fields absent from the payload
/// are left as they are); unknown and malformed ones are skipped by their own length and
/// counted in 'counts'. Returns false if anything was skipped.
bool decode_feedback(std::span<const uint8_t> payload, Feedback& out, ErrorCounts& counts);

/// Decodes the sub-payloads of one command payload (host -> robot) into 'out' (appended).
bool decode_commands(std::span<const uint8_t> payload, std::vector<Command>& out,
                     ErrorCounts& counts);

/// Incremental packet finder for a byte stream in either direction.
///
/// Fed arbitrary chunks: a packet split over many chunks, several packets in one chunk and
/// garbage in between are all handled. A frame whose checksum fails is dropped and counted,
/// and the search resumes at the byte after its header, so a false header in garbage cannot
/// swallow the real packet behind it (kobuki_core does not rescan). The finder never consumes
/// more bytes than the current packet needs: bytes after a packet stay for the next one.
class PacketFinder {
 public:
  PacketFinder() { buffer_.reserve(2 * kMaxPacket); }

  /// Feeds 'bytes' and calls 'on_packet(std::span<const uint8_t> payload)' for each valid
  /// packet, in order. The span is valid during the call only.
  template <class F>
  void feed(std::span<const uint8_t> bytes, F&& on_packet) {
    for (size_t i = 0; i < bytes.size();) {
      if (buffer_.empty()) {
        // Hunting for a header: skip to the next 0xAA without copying the garbage.
        const void* hit = std::memchr(bytes.data() + i, kHeader0, bytes.size() - i);
        const size_t skip = hit == nullptr
                              ? bytes.size() - i
                              : static_cast<size_t>(static_cast<const uint8_t*>(hit) -
                                                    (bytes.data() + i));
        counts_.discarded_bytes += skip;
        i += skip;
        if (i == bytes.size()) {
          return;
        }
      }
      // Take no more than the current frame can still use, so a packet is reported as soon as
      // its last byte arrives, before the bytes behind it are looked at.
      const size_t want = std::min(bytes.size() - i, bytes_needed());
      buffer_.insert(buffer_.end(), bytes.begin() + static_cast<std::ptrdiff_t>(i),
                     bytes.begin() + static_cast<std::ptrdiff_t>(i + want));
      i += want;
      scan(on_packet);
    }
  }

  /// Bytes still missing for the frame in progress (1 while hunting for a header): a reader
  /// that pulls from a device asks for exactly this many, never more.
  size_t bytes_needed() const noexcept;

  /// Bytes held for a frame not yet complete.
  size_t buffered() const noexcept { return buffer_.size(); }

  /// Drops any partial frame (e.g. after a reconnect); the counts stay.
  void reset() noexcept { buffer_.clear(); }

  const ErrorCounts& counts() const noexcept { return counts_; }
  /// The counts, for the decoder to add sub-payload errors to.
  ErrorCounts& counts() noexcept { return counts_; }

 private:
  enum class Step { kNeedMore, kDropped, kPacket };
  /// Looks at the front of the buffer; sets 'frame_size' when a valid packet is there.
  Step examine(size_t& frame_size);

  template <class F>
  void scan(F& on_packet) {
    for (;;) {
      size_t frame_size = 0;
      const Step step = examine(frame_size);
      if (step == Step::kNeedMore) {
        return;
      }
      if (step == Step::kPacket) {
        ++counts_.packets;
        on_packet(std::span<const uint8_t>(buffer_.data() + 3, frame_size - 4));
        buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(frame_size));
      }
    }
  }

  std::vector<uint8_t> buffer_;
  ErrorCounts counts_;
};

}  // namespace airpath::kobuki

#endif  // AIRPATH_KOBUKI__PROTOCOL_CORE_HPP_
