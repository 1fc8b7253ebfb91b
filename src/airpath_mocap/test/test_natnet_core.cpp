// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "airpath_mocap/natnet_core.hpp"
#include "mocap_test_util.hpp"

namespace natnet = airpath::mocap::natnet;
using airpath::mocap::test::all_versions;
using airpath::mocap::test::read_fixture;
using airpath::mocap::test::rich_frame;
using airpath::mocap::test::rich_model_definitions;
using natnet::DecodeErrorKind;
using natnet::Version;

namespace {

constexpr double kTol = 1e-5;  // fixtures/natnet/README.md: values rounded, compare with 1e-5

natnet::FrameOfData decode_frame_fixture(const std::string& name, Version v) {
  natnet::FrameOfData f;
  const auto bytes = read_fixture(name);
  const natnet::DecodeError e = natnet::decode_frame(bytes, v, f);
  EXPECT_FALSE(e) << name << ": " << e.message();
  return f;
}

void expect_vec(const natnet::Vec3f& v, double x, double y, double z, double tol) {
  EXPECT_NEAR(v[0], x, tol);
  EXPECT_NEAR(v[1], y, tol);
  EXPECT_NEAR(v[2], z, tol);
}

void expect_quat(const natnet::Quatf& q, double x, double y, double z, double w, double tol) {
  EXPECT_NEAR(q[0], x, tol);
  EXPECT_NEAR(q[1], y, tol);
  EXPECT_NEAR(q[2], z, tol);
  EXPECT_NEAR(q[3], w, tol);
}

// Rewrites the header's byte count to the datagram's (so the inner checks are what rejects).
std::vector<uint8_t> with_consistent_header(std::vector<uint8_t> d) {
  const auto n = static_cast<uint16_t>(d.size() - 4);
  std::memcpy(d.data() + 2, &n, 2);
  return d;
}

}  // namespace

// --- Real captures (fixtures/natnet/README.md) ------------------------------------------------

TEST(NatnetFixtures, server_info_of_every_capture_decodes_to_the_readme_values) {
  const std::vector<std::pair<std::string, Version>> files{
      {"frame-motive-1.5.0-000.bin", {2, 5, 0, 0}},
      {"frame-motive-1.7.2-000.bin", {2, 7, 0, 0}},
      {"frame-motive-1.9.0-000.bin", {2, 9, 0, 0}}};
  for (const auto& [file, version] : files) {
    natnet::Message m;
    const auto bytes = read_fixture(file);
    ASSERT_EQ(bytes.size(), 268u) << file;
    ASSERT_FALSE(natnet::decode(bytes, Version{}, m)) << file;
    EXPECT_EQ(m.id, natnet::MessageId::kServerInfo);
    const auto& info = std::get<natnet::ServerInfo>(m.body);
    EXPECT_EQ(info.sender.name, "NatNetLib");
    EXPECT_EQ(info.sender.natnet_version, version) << file;
    EXPECT_EQ(info.sender.app_version,
              (std::array<uint8_t, 4>{version.major, version.minor, 0, 0}));
    EXPECT_FALSE(info.has_connection_info);  // pre-3.0: the 264-byte sSender
  }
}

TEST(NatnetFixtures, natnet_2_5_frames_decode_to_the_readme_values) {
  for (const int i : {1, 2}) {
    const auto f =
        decode_frame_fixture("frame-motive-1.5.0-00" + std::to_string(i) + ".bin", {2, 5, 0, 0});
    EXPECT_EQ(f.frame_number, 92880 + i);
    ASSERT_EQ(f.marker_sets.size(), 2u);
    EXPECT_EQ(f.marker_sets[0].name, "Rigid Body 1");
    EXPECT_EQ(f.marker_sets[1].name, "all");
    EXPECT_EQ(f.other_markers_m.size(), 2u);
    ASSERT_EQ(f.rigid_bodies.size(), 1u);
    const auto& rb = f.rigid_bodies[0];
    EXPECT_EQ(rb.id, 1);
    // Frame 2 is 10 um away from frame 1: the README's values, about.
    const double tol = i == 1 ? kTol : 1e-4;
    expect_vec(rb.position_m, -0.26316, 0.03913, 1.12352, tol);
    expect_quat(rb.orientation_xyzw, 0.0003, -0.0015, 0.0016, 1.0, i == 1 ? 5e-5 : 3e-4);
    EXPECT_EQ(rb.marker_ids, (std::vector<int32_t>{1, 2, 3}));
    EXPECT_EQ(rb.marker_positions_m.size(), 3u);
    EXPECT_EQ(f.labeled_markers.size(), 3u);
    EXPECT_EQ(f.timestamp_s, 0.0);  // no timestamp before 2.6
    EXPECT_EQ(f.params, 0);
    if (i == 1) {
      // python-optirx test_unpack.py: the set's markers and the unlabeled ones.
      expect_vec(f.marker_sets[0].markers_m[0], -0.3015673756599426, 0.08478303998708725,
                 1.1143304109573364, kTol);
      expect_vec(f.other_markers_m[1], -0.11109362542629242, 0.1273186355829239, 1.2400494813919067,
                 kTol);
      EXPECT_NEAR(f.legacy_latency, 775.30, 0.01);
    }
  }
}

TEST(NatnetFixtures, natnet_2_7_frames_decode_to_the_readme_values) {
  for (const int i : {1, 2}) {
    const auto f =
        decode_frame_fixture("frame-motive-1.7.2-00" + std::to_string(i) + ".bin", {2, 7, 0, 0});
    EXPECT_EQ(f.frame_number, 411212 + i);
    ASSERT_EQ(f.rigid_bodies.size(), 1u);
    const auto& rb = f.rigid_bodies[0];
    EXPECT_EQ(rb.id, 1);
    expect_vec(rb.position_m, 0.00602, 0.09581, -1.4076, i == 1 ? kTol : 1e-4);
    expect_quat(rb.orientation_xyzw, 0.0, 0.0, 0.0, 1.0, 1e-3);
    EXPECT_EQ(rb.params, 1);
    EXPECT_TRUE(rb.tracking_valid());
    // timestamp = frame / 120 exactly (natnet.md §5): 411213 / 120 = 3426.775 s.
    EXPECT_NEAR(f.timestamp_s, f.frame_number / 120.0, 1e-9);
    if (i == 1) {
      EXPECT_NEAR(f.timestamp_s, 3426.775, kTol);
    }
    for (const auto& lm : f.labeled_markers) {
      EXPECT_EQ(lm.params, 2);
    }
  }
}

TEST(NatnetFixtures, natnet_2_9_frames_decode_to_the_readme_values) {
  for (const int i : {1, 2}) {
    const auto f =
        decode_frame_fixture("frame-motive-1.9.0-00" + std::to_string(i) + ".bin", {2, 9, 0, 0});
    EXPECT_EQ(f.frame_number, 11823216 + i);
    ASSERT_EQ(f.marker_sets.size(), 2u);
    EXPECT_EQ(f.marker_sets[0].name, "Triangle");
    EXPECT_TRUE(f.other_markers_m.empty());
    ASSERT_EQ(f.rigid_bodies.size(), 1u);
    const auto& rb = f.rigid_bodies[0];
    EXPECT_EQ(rb.id, 2);
    const double tol = i == 1 ? kTol : 1e-4;
    expect_vec(rb.position_m, 0.24534, 0.01696, 0.22016, tol);
    expect_quat(rb.orientation_xyzw, 0.00192, -0.01607, -0.00029, -0.99987, i == 1 ? kTol : 1e-4);
    EXPECT_EQ(rb.params, 1);
    ASSERT_EQ(f.labeled_markers.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      const auto& lm = f.labeled_markers[static_cast<size_t>(k)];
      EXPECT_EQ(lm.id, 131073 + k);  // model 2 << 16 | marker 1..3
      EXPECT_EQ(lm.model_id(), 2);
      EXPECT_EQ(lm.marker_id(), k + 1);
      EXPECT_EQ(lm.params, 10);
    }
    EXPECT_TRUE(f.force_plates.empty());
    EXPECT_NEAR(f.timestamp_s, f.frame_number / 120.0, 1e-9);
    if (i == 1) {
      EXPECT_NEAR(f.timestamp_s, 98526.808, 5e-4);
    }
  }
}

TEST(NatnetFixtures, every_capture_re_encodes_byte_for_byte) {
  const std::vector<std::pair<std::string, Version>> files{
      {"frame-motive-1.5.0-000.bin", {}},           {"frame-motive-1.5.0-001.bin", {2, 5, 0, 0}},
      {"frame-motive-1.5.0-002.bin", {2, 5, 0, 0}}, {"frame-motive-1.7.2-000.bin", {}},
      {"frame-motive-1.7.2-001.bin", {2, 7, 0, 0}}, {"frame-motive-1.7.2-002.bin", {2, 7, 0, 0}},
      {"frame-motive-1.9.0-000.bin", {}},           {"frame-motive-1.9.0-001.bin", {2, 9, 0, 0}},
      {"frame-motive-1.9.0-002.bin", {2, 9, 0, 0}}};
  for (const auto& [file, v] : files) {
    const auto bytes = read_fixture(file);
    natnet::Message m;
    ASSERT_FALSE(natnet::decode(bytes, v, m)) << file;
    EXPECT_EQ(natnet::encode(m, v), bytes) << file;
  }
}

TEST(NatnetFixtures, frame_decoded_with_the_wrong_version_is_rejected_not_misread) {
  // natnet.md §8: a 4.1 stream read as 3.x gives junk counts; every such read must fail.
  for (const auto& [file, wrong] :
       std::vector<std::pair<std::string, Version>>{{"frame-motive-1.7.2-001.bin", {2, 5, 0, 0}},
                                                    {"frame-motive-1.9.0-001.bin", {3, 0, 0, 0}},
                                                    {"frame-motive-1.5.0-001.bin", {4, 1, 0, 0}},
                                                    {"frame-motive-1.9.0-001.bin", {2, 7, 0, 0}}}) {
    natnet::FrameOfData f;
    EXPECT_TRUE(natnet::decode_frame(read_fixture(file), wrong, f))
        << file << " as " << wrong.to_string();
  }
}

// --- Round trips ----------------------------------------------------------------------------

TEST(NatnetCodec, frame_round_trips_in_every_version) {
  const natnet::FrameOfData frame = rich_frame();
  for (const Version& v : all_versions()) {
    std::vector<uint8_t> bytes;
    natnet::encode_frame(frame, v, bytes);
    natnet::FrameOfData back;
    const natnet::DecodeError e = natnet::decode_frame(bytes, v, back);
    ASSERT_FALSE(e) << v.to_string() << ": " << e.message();
    EXPECT_EQ(back, natnet::normalized(frame, v)) << v.to_string();
    // What each version carries (natnet.md §3 per-version table).
    EXPECT_EQ(back.skeletons.empty(), !v.at_least(2, 1)) << v.to_string();
    EXPECT_EQ(back.labeled_markers.empty(), !v.at_least(2, 3)) << v.to_string();
    EXPECT_EQ(back.assets.empty(), !v.at_least(4, 1)) << v.to_string();
    EXPECT_EQ(back.rigid_bodies[0].marker_positions_m.empty(), v.at_least(3, 0)) << v.to_string();
    EXPECT_EQ(back.force_plates.empty(), !v.at_least(2, 9)) << v.to_string();
    EXPECT_EQ(back.devices.empty(), !v.at_least(2, 11)) << v.to_string();
    std::vector<uint8_t> again;
    natnet::encode_frame(back, v, again);
    EXPECT_EQ(again, bytes) << v.to_string();
  }
}

TEST(NatnetCodec, model_definitions_round_trip_in_every_version) {
  const natnet::ModelDefinitions defs = rich_model_definitions();
  for (const Version& v : all_versions()) {
    const auto bytes = natnet::encode({natnet::MessageId::kModelDef, defs}, v);
    natnet::Message m;
    const natnet::DecodeError e = natnet::decode(bytes, v, m);
    ASSERT_FALSE(e) << v.to_string() << ": " << e.message();
    const auto& back = std::get<natnet::ModelDefinitions>(m.body);
    EXPECT_EQ(back, natnet::normalized(defs, v)) << v.to_string();
    ASSERT_NE(back.find_rigid_body(2), nullptr);
    EXPECT_EQ(back.find_rigid_body(2)->name, v.at_least(2, 0) ? "wand" : "");
    EXPECT_EQ(back.assets.size(), v.at_least(4, 1) ? 1u : 0u);
  }
}

TEST(NatnetCodec, sizes_match_the_reference_minimal_frames) {
  // natnet.md §3: one rigid body, nothing else: 120 B in 3.x, 164 B in 4.1.
  natnet::FrameOfData f;
  f.rigid_bodies.push_back({});
  std::vector<uint8_t> bytes;
  natnet::encode_frame(f, {3, 0, 0, 0}, bytes);
  EXPECT_EQ(bytes.size(), 120u);
  natnet::encode_frame(f, {4, 1, 0, 0}, bytes);
  EXPECT_EQ(bytes.size(), 164u);
}

TEST(NatnetCodec, server_info_has_264_bytes_before_3_0_and_279_after) {
  natnet::ServerInfo info;
  info.sender = {"Motive", {3, 1, 0, 0}, {4, 1, 0, 0}};
  info.has_connection_info = true;
  info.high_res_clock_frequency = 3'312'787;
  info.data_port = 1511;
  info.is_multicast = true;
  info.multicast_group = {239, 255, 42, 99};
  auto bytes = natnet::encode({natnet::MessageId::kServerInfo, info}, {});
  EXPECT_EQ(bytes.size(), 4u + 279u);
  natnet::Message m;
  ASSERT_FALSE(natnet::decode(bytes, {}, m));
  EXPECT_EQ(std::get<natnet::ServerInfo>(m.body), info);
  // Garbage after the name's NUL is ignored (natnet.md §1).
  bytes[4 + 10] = 'X';
  ASSERT_FALSE(natnet::decode(bytes, {}, m));
  EXPECT_EQ(std::get<natnet::ServerInfo>(m.body).sender.name, "Motive");
}

TEST(NatnetCodec, connect_variants_of_real_clients_are_all_accepted) {
  // natnet.md §2: 0 B (SDK 3.1), "Ping" (2.x), 264 B (NatNetLib 3.0), 269 B (libNatNet 4.4),
  // 271 B (Python sample), 273 B (SDK 4.3 PacketClient).
  natnet::ConnectRequest c;
  c.has_sender = true;
  c.sender = {"NatNetLib", {4, 4, 0, 0}, {4, 4, 0, 0}};
  c.has_options = true;
  c.requested_version = {4, 2, 0, 0};
  const auto full = natnet::encode({natnet::MessageId::kConnect, c}, {});
  ASSERT_EQ(full.size(), 4u + 269u);
  for (const size_t payload : {0u, 5u, 264u, 269u, 271u, 273u}) {
    std::vector<uint8_t> d(full.begin(), full.begin() + 4 + std::min<size_t>(payload, 269));
    d.resize(4 + payload, 0);
    if (payload == 5) {
      std::memcpy(d.data() + 4, "Ping", 5);
    }
    d = with_consistent_header(d);
    natnet::Message m;
    ASSERT_FALSE(natnet::decode(d, {}, m)) << payload;
    const auto& got = std::get<natnet::ConnectRequest>(m.body);
    EXPECT_EQ(got.has_sender, payload >= 264) << payload;
    EXPECT_EQ(got.has_options, payload >= 269) << payload;
    if (payload >= 269) {
      EXPECT_EQ(got.requested_version, (Version{4, 2, 0, 0}));
    }
  }
}

TEST(NatnetCodec, commands_and_replies_round_trip) {
  const std::vector<natnet::Message> messages{
      {natnet::MessageId::kRequest, natnet::Request{"FrameRate"}},
      {natnet::MessageId::kResponse, natnet::Response::from_float(120.0F)},
      {natnet::MessageId::kResponse, natnet::Response{true, "Bitstream,4.1", {}}},
      {natnet::MessageId::kMessageString, natnet::MessageString{"hello"}},
      {natnet::MessageId::kKeepAlive, natnet::Empty{}},
      {natnet::MessageId::kRequestModelDef, natnet::Empty{}},
      {natnet::MessageId::kDisconnect, natnet::Empty{}},
      {natnet::MessageId::kEchoRequest, natnet::EchoRequest{123456789}},
      {natnet::MessageId::kEchoResponse, natnet::EchoResponse{123456789, 987654321}},
      {natnet::MessageId::kUnrecognizedRequest, natnet::Opaque{{1, 2, 3}}}};
  for (const auto& msg : messages) {
    const auto bytes = natnet::encode(msg, {3, 0, 0, 0});
    natnet::Message back;
    ASSERT_FALSE(natnet::decode(bytes, {3, 0, 0, 0}, back)) << natnet::to_string(msg.id);
    EXPECT_EQ(back, msg) << natnet::to_string(msg.id);
  }
  // FrameRate answer: 120.0 = bytes 00 00 F0 42 (natnet.md §5).
  const auto r =
      natnet::encode({natnet::MessageId::kResponse, natnet::Response::from_float(120.0F)}, {});
  EXPECT_EQ(std::vector<uint8_t>(r.begin() + 4, r.end()),
            (std::vector<uint8_t>{0x00, 0x00, 0xF0, 0x42}));
}

TEST(NatnetCodec, encoder_refuses_what_the_wire_cannot_carry) {
  natnet::FrameOfData f;
  f.marker_sets.push_back({std::string("a\0b", 3), {}});
  std::vector<uint8_t> out;
  EXPECT_THROW(natnet::encode_frame(f, {3, 0, 0, 0}, out), natnet::EncodeError);
  natnet::FrameOfData big;
  big.other_markers_m.resize(6000);  // 72 kB > 65503 B
  EXPECT_THROW(natnet::encode_frame(big, {3, 0, 0, 0}, out), natnet::EncodeError);
  natnet::FrameOfData odd;
  natnet::RigidBody rb;
  rb.marker_positions_m.resize(3);
  rb.marker_ids = {1, 2};
  odd.rigid_bodies.push_back(rb);
  EXPECT_THROW(natnet::encode_frame(odd, {2, 9, 0, 0}, out), natnet::EncodeError);
  EXPECT_NO_THROW(natnet::encode_frame(odd, {3, 0, 0, 0}, out));  // 3.0+ carries no marker arrays
  EXPECT_THROW(natnet::encode_frame(f, {1, 5, 0, 0}, out), natnet::EncodeError);
}

// --- Rejection ------------------------------------------------------------------------------

TEST(NatnetCodec, truncating_any_datagram_at_any_byte_is_rejected) {
  std::vector<std::pair<std::vector<uint8_t>, Version>> datagrams;
  for (const Version& v : all_versions()) {
    std::vector<uint8_t> bytes;
    natnet::encode_frame(rich_frame(), v, bytes);
    datagrams.emplace_back(bytes, v);
    datagrams.emplace_back(
        natnet::encode({natnet::MessageId::kModelDef, rich_model_definitions()}, v), v);
  }
  for (const char* f :
       {"frame-motive-1.5.0-001.bin", "frame-motive-1.7.2-001.bin", "frame-motive-1.9.0-002.bin"}) {
    const std::string name(f);
    const Version v{2, static_cast<uint8_t>(name[15] == '5' ? 5 : name[15] == '7' ? 7 : 9), 0, 0};
    datagrams.emplace_back(read_fixture(name), v);
  }
  datagrams.emplace_back(read_fixture("frame-motive-1.9.0-000.bin"), Version{});
  size_t cases = 0;
  for (const auto& [bytes, v] : datagrams) {
    natnet::Message m;
    ASSERT_FALSE(natnet::decode(bytes, v, m));
    for (size_t cut = 0; cut < bytes.size(); ++cut) {
      const std::vector<uint8_t> raw(bytes.begin(),
                                     bytes.begin() + static_cast<std::ptrdiff_t>(cut));
      EXPECT_TRUE(natnet::decode(raw, v, m)) << v.to_string() << " cut at " << cut;
      if (cut >= 4) {
        // Header fixed up to the shorter length: the content checks must catch it.
        const natnet::DecodeError e = natnet::decode(with_consistent_header(raw), v, m);
        EXPECT_TRUE(e) << v.to_string() << " cut at " << cut << " with a consistent header";
        EXPECT_NE(e.kind, DecodeErrorKind::kLengthMismatch);
      }
      cases += 2;
    }
  }
  EXPECT_GT(cases, 10000u);
}

TEST(NatnetCodec, inconsistent_content_is_rejected_with_its_kind) {
  const Version v41{4, 1, 0, 0};
  std::vector<uint8_t> good;
  natnet::encode_frame(rich_frame(), v41, good);
  natnet::FrameOfData f;
  auto expect_kind = [&](std::vector<uint8_t> d, DecodeErrorKind kind, const Version& v,
                         const char* what) {
    const natnet::DecodeError e = natnet::decode_frame(d, v, f);
    EXPECT_EQ(e.kind, kind) << what << ": " << e.message();
  };
  // Marker set count (payload offset 4, datagram offset 8) negative.
  auto d = good;
  const int32_t minus = -1;
  std::memcpy(d.data() + 8, &minus, 4);
  expect_kind(d, DecodeErrorKind::kBadCount, v41, "negative count");
  // A count far larger than the bytes left.
  d = good;
  const int32_t huge = 100000000;
  std::memcpy(d.data() + 8, &huge, 4);
  expect_kind(d, DecodeErrorKind::kBadCount, v41, "huge count");
  // 4.1 section byte count (datagram offset 12) one too small.
  d = good;
  int32_t size = 0;
  std::memcpy(&size, d.data() + 12, 4);
  --size;
  std::memcpy(d.data() + 12, &size, 4);
  expect_kind(d, DecodeErrorKind::kSectionSize, v41, "section size");
  // End-of-data tag not zero.
  d = good;
  d[d.size() - 1] = 1;
  expect_kind(d, DecodeErrorKind::kBadEndTag, v41, "eod");
  // Bytes after the end tag.
  d = good;
  d.push_back(0);
  expect_kind(with_consistent_header(d), DecodeErrorKind::kTrailingBytes, v41, "trailing");
  expect_kind(d, DecodeErrorKind::kLengthMismatch, v41, "length mismatch");
  // A string without NUL: a 3.0 frame cut inside its only marker set's name (the name starts
  // at datagram byte 12: header, frame number, set count).
  natnet::FrameOfData named;
  named.marker_sets.push_back({"abcdefghijklmnop", {}});
  std::vector<uint8_t> s;
  natnet::encode_frame(named, {3, 0, 0, 0}, s);
  s.resize(12 + 10);
  expect_kind(with_consistent_header(s), DecodeErrorKind::kUnterminatedString, {3, 0, 0, 0},
              "string");
  // Versions the codec does not know.
  expect_kind(good, DecodeErrorKind::kUnsupportedVersion, Version{}, "no version");
  expect_kind(good, DecodeErrorKind::kUnsupportedVersion, Version{5, 0, 0, 0}, "5.0");
  expect_kind({7, 0}, DecodeErrorKind::kTooShort, v41, "2 bytes");
  natnet::Message m;
  EXPECT_EQ(natnet::decode(std::vector<uint8_t>{55, 0, 0, 0}, v41, m).kind,
            DecodeErrorKind::kUnknownMessage);
}

TEST(NatnetCodec, unknown_description_types_are_skipped_by_their_4_1_byte_count) {
  const Version v41{4, 1, 0, 0};
  auto bytes = natnet::encode({natnet::MessageId::kModelDef, rich_model_definitions()}, v41);
  // Append a description of type 42 with 3 bytes of body and count it.
  int32_t n = 0;
  std::memcpy(&n, bytes.data() + 4, 4);
  ++n;
  std::memcpy(bytes.data() + 4, &n, 4);
  for (const int32_t word : {42, 3}) {
    const auto* p = reinterpret_cast<const uint8_t*>(&word);
    bytes.insert(bytes.end(), p, p + 4);
  }
  bytes.insert(bytes.end(), {1, 2, 3});
  bytes = with_consistent_header(bytes);
  natnet::Message m;
  ASSERT_FALSE(natnet::decode(bytes, v41, m));
  const auto& defs = std::get<natnet::ModelDefinitions>(m.body);
  EXPECT_EQ(defs.skipped_unknown, 1u);
  EXPECT_EQ(defs.rigid_bodies.size(), 2u);
  // Before 4.1 there is no byte count to skip by: rejected.
  auto old = natnet::encode({natnet::MessageId::kModelDef, rich_model_definitions()}, {3, 0, 0, 0});
  std::memcpy(&n, old.data() + 4, 4);
  ++n;
  std::memcpy(old.data() + 4, &n, 4);
  const int32_t type = 42;
  const auto* p = reinterpret_cast<const uint8_t*>(&type);
  old.insert(old.end(), p, p + 4);
  EXPECT_EQ(natnet::decode(with_consistent_header(old), {3, 0, 0, 0}, m).kind,
            DecodeErrorKind::kUnknownDescription);
}

TEST(NatnetCodec, random_corruption_never_reads_past_the_datagram) {
  // Flipped bytes, never a crash: every result is either a clean error or a frame.
  std::mt19937 rng(7);
  size_t rejected = 0;
  for (const Version& v : all_versions()) {
    std::vector<uint8_t> good;
    natnet::encode_frame(rich_frame(), v, good);
    natnet::FrameOfData f;
    for (int i = 0; i < 400; ++i) {
      auto d = good;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k) {
        d[4 + rng() % (d.size() - 4)] = static_cast<uint8_t>(rng());
      }
      const natnet::DecodeError e = natnet::decode_frame(d, v, f);
      rejected += e ? 1 : 0;
      if (e) {
        EXPECT_LE(e.offset, d.size());
      }
    }
  }
  EXPECT_GT(rejected, 0u);
}

TEST(NatnetVersion, parses_short_and_long_forms_only) {
  EXPECT_EQ(Version::parse("4.1"), (Version{4, 1, 0, 0}));
  EXPECT_EQ(Version::parse("2.9.0.1"), (Version{2, 9, 0, 1}));
  for (const char* bad : {"", "4", "4.", "4.1.0", "a.b", "4.1x", "300.1", "-1.0"}) {
    EXPECT_FALSE(Version::parse(bad).has_value()) << bad;
  }
  EXPECT_TRUE((Version{4, 2, 0, 0}).has_section_sizes());
  EXPECT_FALSE((Version{4, 0, 0, 0}).has_section_sizes());
  EXPECT_FALSE(natnet::frame_version_supported({1, 9, 0, 0}));
}
