// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "airpath_kobuki/protocol_core.hpp"
#include "airpath_kobuki/protocol_json.hpp"
#include "test_helpers.hpp"

using namespace airpath::kobuki;        // NOLINT
using namespace airpath::kobuki::test;  // NOLINT

namespace {

/// Decodes the one packet in 'packet' (which must be exactly one valid frame).
Feedback decode_one(const std::vector<uint8_t>& packet, ErrorCounts* counts = nullptr) {
  PacketFinder finder;
  Feedback out;
  int found = 0;
  finder.feed(packet, [&](std::span<const uint8_t> payload) {
    decode_feedback(payload, out, finder.counts());
    ++found;
  });
  EXPECT_EQ(found, 1);
  if (counts != nullptr) {
    *counts = finder.counts();
  }
  return out;
}

std::vector<Command> decode_commands_of(const std::vector<uint8_t>& packet) {
  PacketFinder finder;
  std::vector<Command> out;
  finder.feed(packet, [&](std::span<const uint8_t> payload) {
    EXPECT_TRUE(decode_commands(payload, out, finder.counts()));
  });
  EXPECT_EQ(finder.counts().errors(), 0u);
  return out;
}

}  // namespace

// rust-aarhus/kobuki-interface's vector (kobuki.md §5).
TEST(Protocol, base_control_speed_100_radius_minus_100_encodes_to_known_bytes) {
  EXPECT_EQ(hex(encode_command(BaseControl{100, -100})), "AA 55 06 01 04 64 00 9C FF 04");
}

TEST(Protocol, velocity_converts_to_speed_and_radius_as_kobuki_core_does) {
  // R = 1000 * 0.2 / 0.5 = 400 mm; outer wheel (400 + 115) * 0.5 = 257.5 -> 257 (truncated).
  EXPECT_EQ(hex(encode_command(base_control_from_velocity(0.2, 0.5))),
            "AA 55 06 01 04 01 01 90 01 92");
  // Pure spin: speed = 1000 * 0.23 * 1 / 2 = 115, radius +1.
  EXPECT_EQ(hex(encode_command(base_control_from_velocity(0.0, 1.0))),
            "AA 55 06 01 04 73 00 01 00 71");
}

TEST(Protocol, every_worked_example_of_the_reference_table_matches) {
  struct Case {
    double v, w;
    const char* packet;
  };
  const Case cases[] = {
    {0.0, 0.0, "AA 55 06 01 04 00 00 00 00 03"},   {0.1, 0.0, "AA 55 06 01 04 64 00 00 00 67"},
    {0.2, 0.0, "AA 55 06 01 04 C8 00 00 00 CB"},   {-0.2, 0.0, "AA 55 06 01 04 38 FF 00 00 C4"},
    {0.0, 1.0, "AA 55 06 01 04 73 00 01 00 71"},   {0.0, -1.0, "AA 55 06 01 04 8D FF 01 00 70"},
    {0.2, 0.5, "AA 55 06 01 04 01 01 90 01 92"},   {0.2, -0.5, "AA 55 06 01 04 01 01 70 FE 8D"},
    {-0.2, 0.5, "AA 55 06 01 04 FF FE 70 FE 8C"},  {0.3, 0.3, "AA 55 06 01 04 4E 01 E8 03 A7"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(hex(encode_command(base_control_from_velocity(c.v, c.w))), c.packet)
      << "v " << c.v << " w " << c.w;
  }
}

TEST(Protocol, other_commands_encode_to_the_reference_packets) {
  EXPECT_EQ(hex(encode_command(RequestExtra{})), "AA 55 04 09 02 0B 00 04");
  EXPECT_EQ(hex(encode_command(GetControllerGain{})), "AA 55 03 0E 01 00 0C");
  EXPECT_EQ(hex(encode_command(SoundSequence{SoundSequence::kButton})), "AA 55 03 04 01 03 05");
  EXPECT_EQ(hex(encode_command(GeneralPurposeOutput{})), "AA 55 04 0C 02 F0 00 FA");
  EXPECT_EQ(hex(encode_command(GeneralPurposeOutput{0x00F0 | GeneralPurposeOutput::kLed1Green})),
            "AA 55 04 0C 02 F0 02 F8");
  EXPECT_EQ(hex(encode_command(SetControllerGain{})),
            "AA 55 0F 0D 0D 00 A0 86 01 00 64 00 00 00 D0 07 00 00 9B");
  // 440 Hz: 1 / (440 * 2.75e-6) = 826.4 -> 826 = 0x033A; 100 ms = 0x64.
  EXPECT_EQ(hex(encode_command(Sound{Sound::note_for(440.0), 100})), "AA 55 05 03 03 3A 03 64 58");
}

TEST(Protocol, conversion_saturates_truncates_and_stops_on_non_finite_input) {
  // 10 m/s straight: 10000 mm/s fits int16; 100 m/s saturates at 32767 (kobuki#246).
  EXPECT_EQ(base_control_from_velocity(10.0, 0.0), (BaseControl{10000, 0}));
  EXPECT_EQ(base_control_from_velocity(100.0, 0.0), (BaseControl{32767, 0}));
  EXPECT_EQ(base_control_from_velocity(-100.0, 0.0), (BaseControl{-32768, 0}));
  // 0.1999 m/s -> 199.9 mm/s truncates toward zero to 199, and -199.9 to -199.
  EXPECT_EQ(base_control_from_velocity(0.1999, 0.0).speed_mm_s, 199);
  EXPECT_EQ(base_control_from_velocity(-0.1999, 0.0).speed_mm_s, -199);
  // |R| <= 1 mm is a spin: 0.0004 / 0.5 = 0.8 mm.
  EXPECT_EQ(base_control_from_velocity(0.0004, 0.5), (BaseControl{57, 1}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(base_control_from_velocity(nan, 0.3), (BaseControl{0, 0}));
  EXPECT_EQ(base_control_from_velocity(0.3, std::numeric_limits<double>::infinity()),
            (BaseControl{0, 0}));
}

TEST(Protocol, firmware_model_turns_speed_and_radius_into_wheel_speeds) {
  // (257, 400): right (outer) 257, left 257 * 285 / 515 = 142.2 -> 142 mm/s (kobuki.md §2.2).
  EXPECT_EQ(firmware_wheel_speeds({257, 400}), (WheelSpeedsMm{142, 257}));
  EXPECT_EQ(firmware_wheel_speeds({257, -400}), (WheelSpeedsMm{257, 142}));
  EXPECT_EQ(firmware_wheel_speeds({200, 0}), (WheelSpeedsMm{200, 200}));
  EXPECT_EQ(firmware_wheel_speeds({115, 1}), (WheelSpeedsMm{-115, 115}));
  EXPECT_EQ(firmware_wheel_speeds({115, -1}), (WheelSpeedsMm{115, -115}));
  // |radius| < 115: the inner wheel turns backwards, 100 * (50 - 115) / 165 = -39.4 -> -39.
  EXPECT_EQ(firmware_wheel_speeds({100, 50}), (WheelSpeedsMm{-39, 100}));
}

// kobuki_core's velocity_commands demo checks its own conversion against the firmware model
// over vx in [-0.3, 0.3], wz in [-0.5, 0.5] to 2.5 mm/s per wheel (kobuki.md §5).
TEST(Protocol, conversion_and_firmware_model_agree_within_2_5_mm_s_per_wheel) {
  for (int iv = -30; iv <= 30; ++iv) {
    for (int iw = -10; iw <= 10; ++iw) {
      const double v = iv * 0.01;
      const double w = iw * 0.05;
      const WheelSpeedsMm got = firmware_wheel_speeds(base_control_from_velocity(v, w));
      const double left = 1000.0 * (v - w * kWheelBaseM / 2.0);
      const double right = 1000.0 * (v + w * kWheelBaseM / 2.0);
      EXPECT_NEAR(got.left_mm_s, left, 2.5) << "v " << v << " w " << w;
      EXPECT_NEAR(got.right_mm_s, right, 2.5) << "v " << v << " w " << w;
    }
  }
}

TEST(Protocol, every_command_round_trips_through_encode_and_decode) {
  const std::vector<Command> commands = {
    BaseControl{-257, -400}, Sound{826, 100}, SoundSequence{SoundSequence::kError},
    RequestExtra{RequestExtra::kFirmwareVersion}, GeneralPurposeOutput{0x0AF3},
    SetControllerGain{1, 123456, 789, 4242}, GetControllerGain{}};
  for (const Command& c : commands) {
    const auto decoded = decode_commands_of(encode_command(c));
    ASSERT_EQ(decoded.size(), 1u);
    EXPECT_EQ(decoded[0], c) << "command index " << c.index();
  }
  // All of them in one packet, back to back.
  std::vector<uint8_t> payload;
  for (const Command& c : commands) {
    append_command(payload, c);
  }
  EXPECT_EQ(decode_commands_of(frame_packet(payload)), commands);
}

TEST(Protocol, every_feedback_subpayload_round_trips_through_encode_and_decode) {
  Feedback f;
  f.basic = BasicSensorData{0xE8C0, 0x05, 0x02, 0x04, 65535, 1, -100, 99, 0x07, 22, 167, 0x03};
  f.docking_ir = DockingIr{0x01, 0x0A, 0x30};
  f.inertial = Inertial{-17999, 12345, {1, 2, 3}};
  f.cliff = CliffPsd{4095, 0, 2048};
  f.current = Current{12, 250};
  f.hardware_version = Version{1, 0, 4, false};
  f.firmware_version = Version{1, 2, 0, false};
  RawGyro g;
  g.frame_id = 255;
  g.count = 3;
  g.samples[0] = {-1, 2, -32768};
  g.samples[1] = {32767, 0, 5};
  g.samples[2] = {7, -8, 9};
  f.raw_gyro = g;
  f.gpi = GeneralPurposeInput{0x000F, {4095, 1, 2, 3}, {0, 0, 0}};
  f.unique_id = UniqueId{97713968u, 842422349u, 1361404194u};
  f.controller_info = ControllerInfo{1, 100000, 100, 2000};
  ErrorCounts counts;
  EXPECT_EQ(decode_one(encode_feedback(f), &counts), f);
  EXPECT_EQ(counts.errors(), 0u);

  // And each sub-payload on its own.
  Feedback empty;
  auto only = [&](auto member) {
    Feedback one;
    one.*member = f.*member;
    EXPECT_EQ(decode_one(encode_feedback(one)), one);
    EXPECT_NE(one, empty);
  };
  only(&Feedback::basic);
  only(&Feedback::docking_ir);
  only(&Feedback::inertial);
  only(&Feedback::cliff);
  only(&Feedback::current);
  only(&Feedback::hardware_version);
  only(&Feedback::firmware_version);
  only(&Feedback::raw_gyro);
  only(&Feedback::gpi);
  only(&Feedback::unique_id);
  only(&Feedback::controller_info);
}

TEST(Protocol, streamed_feedback_has_len_77_as_real_packets_do) {
  // 17 + 5 + 9 + 8 + 4 + 16 + 18 = 77 = 0x4D payload bytes, 81 on the wire (kobuki.md §1).
  const auto packet = encode_feedback(streamed_feedback(0xE8C0, 0, 0));
  ASSERT_EQ(packet.size(), 81u);
  EXPECT_EQ(hex({packet.begin(), packet.begin() + 7}), "AA 55 4D 01 0F C0 E8");
}

TEST(Protocol, legacy_two_byte_versions_decode_as_kobuki_core_reads_them) {
  auto version = [](const char* hex_packet) {
    return decode_one(bytes(hex_packet)).firmware_version;
  };
  // u16 104 = 0x0068 -> 1.0.4; 10100 = 0x2774 -> 1.1.0; 123 = 0x007B -> 1.0.0.
  EXPECT_EQ(version("AA 55 04 0B 02 68 00 65")->to_string(), "1.0.4");
  EXPECT_EQ(version("AA 55 04 0B 02 74 27 5E")->to_string(), "1.1.0");
  EXPECT_EQ(version("AA 55 04 0B 02 7B 00 76")->to_string(), "1.0.0");
  EXPECT_TRUE(version("AA 55 04 0B 02 68 00 65")->legacy);
}

TEST(Protocol, unknown_subpayload_is_skipped_by_its_length_and_counted) {
  // ID 42 with 3 bytes, then DockingIr: the decoder skips 42 and still reads DockingIr.
  std::vector<uint8_t> payload = {42, 3, 0xAA, 0x55, 0x01};
  Feedback ir;
  ir.docking_ir = DockingIr{1, 2, 3};
  append_feedback(payload, ir);
  ErrorCounts counts;
  const Feedback f = decode_one(frame_packet(payload), &counts);
  EXPECT_EQ(f.docking_ir, ir.docking_ir);
  ASSERT_EQ(f.unknown.size(), 1u);
  EXPECT_EQ(f.unknown[0], (UnknownSubpayload{42, 3}));
  EXPECT_EQ(counts.unknown_subpayloads, 1u);
  EXPECT_EQ(counts.malformed_subpayloads, 0u);
}

TEST(Protocol, malformed_and_truncated_subpayloads_are_counted_and_do_not_stop_good_ones) {
  // BasicSensorData with L = 14 instead of 15: malformed, skipped; the Current after it is read.
  std::vector<uint8_t> payload = {1, 14};
  payload.resize(16, 0);
  Feedback cur;
  cur.current = Current{5, 6};
  append_feedback(payload, cur);
  ErrorCounts counts;
  Feedback f = decode_one(frame_packet(payload), &counts);
  EXPECT_FALSE(f.basic.has_value());
  EXPECT_EQ(f.current, cur.current);
  EXPECT_EQ(counts.malformed_subpayloads, 1u);
  // Raw gyro whose value count is not a multiple of 3.
  counts = {};
  f = decode_one(bytes("AA 55 06 0D 04 00 01 34 12 28"), &counts);
  EXPECT_FALSE(f.raw_gyro.has_value());
  EXPECT_EQ(counts.malformed_subpayloads, 1u);
  // A length running past the payload end ("malformed sub-payload detected" in kobuki_core).
  counts = {};
  f = decode_one(bytes("AA 55 04 06 05 01 02 04"), &counts);
  EXPECT_FALSE(f.current.has_value());
  EXPECT_EQ(counts.truncated_subpayloads, 1u);
}

TEST(Protocol, framing_rejects_empty_and_oversized_payloads) {
  EXPECT_THROW(frame_packet({}), std::invalid_argument);
  const std::vector<uint8_t> big(256, 0);
  EXPECT_THROW(frame_packet(big), std::invalid_argument);
  const std::vector<uint8_t> max(255, 0);
  EXPECT_EQ(frame_packet(max).size(), 259u);
}

TEST(Protocol, versions_parse_and_print) {
  EXPECT_EQ(Version::parse("1.2.0"), (Version{1, 2, 0, false}));
  EXPECT_FALSE(Version::parse("1.2").has_value());
  EXPECT_FALSE(Version::parse("1.2.0x").has_value());
  EXPECT_FALSE(Version::parse("1.256.0").has_value());
  EXPECT_EQ((UniqueId{97713968u, 842422349u, 1361404194u}).to_string(),
            "97713968-842422349-1361404194");
}

TEST(ProtocolJson, feedback_prints_the_documented_keys) {
  Feedback f = streamed_feedback(20, 65535, 1, -9000);
  f.basic->battery_dv = 167;
  f.inertial->angle_rate_cdeg_s = 1234;
  const std::string json = to_json(f);
  EXPECT_NE(json.find("\"basic_sensor\": {\"timestamp_ms\": 20, \"bumper\": 0, \"wheel_drop\": 0, "
                      "\"cliff\": 0, \"left_encoder\": 65535, \"right_encoder\": 1"),
            std::string::npos)
    << json;
  EXPECT_NE(json.find("\"battery_v\": 16.7, \"overcurrent\": 0}"), std::string::npos) << json;
  EXPECT_NE(json.find("\"inertial\": {\"angle_deg\": -90.00, \"angle_rate_deg_s\": 12.34}"),
            std::string::npos)
    << json;
  for (const char* key : {"docking_ir", "cliff", "current", "raw_gyro", "general_purpose_input"}) {
    EXPECT_NE(json.find(std::string("\"") + key + "\": {"), std::string::npos) << key;
  }
  ErrorCounts c;
  c.packets = 3;
  c.checksum_errors = 1;
  EXPECT_EQ(to_json(c),
            "{\"errors\": {\"packets\": 3, \"discarded_bytes\": 0, \"checksum_errors\": 1, "
            "\"bad_length\": 0, \"unknown_subpayloads\": 0, \"malformed_subpayloads\": 0, "
            "\"truncated_subpayloads\": 0}}");
}
