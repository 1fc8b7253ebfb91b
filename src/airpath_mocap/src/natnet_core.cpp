// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_mocap/natnet_core.hpp"

#include <bit>
#include <charconv>
#include <cstring>
#include <limits>
#include <type_traits>

namespace airpath::mocap::natnet {

// NatNet is little-endian on the wire (natnet.md §1); fields are copied as host values.
static_assert(std::endian::native == std::endian::little,
              "the NatNet codec assumes a little-endian host");

namespace {

// ---------------------------------------------------------------------------------------------
// Decoding
// ---------------------------------------------------------------------------------------------

struct Failure {
  DecodeError error;
};

// Bounds-checked little-endian reader over one payload. Every read checks the bytes left first;
// a failure throws Failure (caught at the API boundary) with the offset and the field.
class ByteReader {
 public:
  ByteReader(std::span<const uint8_t> payload, size_t base) : bytes_(payload), base_(base) {}

  size_t offset() const { return pos_; }
  size_t remaining() const { return bytes_.size() - pos_; }

  template <class T>
  T get(const char* field) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }

  Vec3f vec3(const char* field) {
    need(12, field);
    Vec3f v;
    std::memcpy(v.data(), bytes_.data() + pos_, 12);
    pos_ += 12;
    return v;
  }

  Quatf quat(const char* field) {
    need(16, field);
    Quatf q;
    std::memcpy(q.data(), bytes_.data() + pos_, 16);
    pos_ += 16;
    return q;
  }

  /// A count of elements of at least 'min_each' bytes each that must fit in the bytes left.
  int32_t count(size_t min_each, const char* field) {
    const size_t at = pos_;
    const int32_t n = get<int32_t>(field);
    if (n < 0 || static_cast<uint64_t>(n) * min_each > remaining()) {
      pos_ = at;
      fail(DecodeErrorKind::kBadCount, field);
    }
    return n;
  }

  void cstring(std::string& out, const char* field) {
    const void* nul = std::memchr(bytes_.data() + pos_, 0, remaining());
    if (nul == nullptr) {
      fail(DecodeErrorKind::kUnterminatedString, field);
    }
    const size_t len =
        static_cast<size_t>(static_cast<const uint8_t*>(nul) - (bytes_.data() + pos_));
    out.assign(reinterpret_cast<const char*>(bytes_.data() + pos_), len);
    pos_ += len + 1;
  }

  std::string cstring(const char* field) {
    std::string s;
    cstring(s, field);
    return s;
  }

  void skip(size_t n, const char* field) {
    need(n, field);
    pos_ += n;
  }

  std::span<const uint8_t> rest() const { return bytes_.subspan(pos_); }

  /// Names the element being read, for error messages ("rigid body", 2, 3).
  void at(const char* section, int32_t index = -1, int32_t count = 0) {
    section_ = section;
    index_ = index;
    count_ = count;
  }

  [[noreturn]] void fail(DecodeErrorKind kind, const char* field) const {
    std::string detail = section_ == nullptr ? "" : section_;
    if (index_ >= 0) {
      detail += " " + std::to_string(index_ + 1) + " of " + std::to_string(count_);
    }
    if (field != nullptr && *field != '\0') {
      detail += detail.empty() ? field : std::string(": ") + field;
    }
    throw Failure{DecodeError{kind, base_ + pos_, std::move(detail)}};
  }

  void expect_end() const {
    if (remaining() != 0) {
      fail(DecodeErrorKind::kTrailingBytes, "bytes after the end of the message");
    }
  }

 private:
  void need(size_t n, const char* field) const {
    if (remaining() < n) {
      fail(DecodeErrorKind::kTruncated, field);
    }
  }

  std::span<const uint8_t> bytes_;
  size_t base_;
  size_t pos_ = 0;
  const char* section_ = nullptr;
  int32_t index_ = -1;
  int32_t count_ = 0;
};

// Minimum wire size of one rigid body of the frame in 'v' (natnet.md §3 "RB").
size_t rigid_body_min_bytes(const Version& v) {
  size_t n = 32;  // id + position + quaternion
  if (!v.at_least(3, 0)) {
    n += 4;  // marker count
  }
  if (v.at_least(2, 0)) {
    n += 4;  // mean error
  }
  if (v.at_least(2, 6)) {
    n += 2;  // params
  }
  return n;
}

size_t labeled_marker_min_bytes(const Version& v) {
  size_t n = 20;  // id + position + size
  if (v.at_least(2, 6)) {
    n += 2;
  }
  if (v.at_least(3, 0)) {
    n += 4;
  }
  return n;
}

// One frame section: count, (4.1+) byte count, then 'body(n)'; the byte count must match.
template <class F>
void read_section(ByteReader& r, const Version& v, const char* name, size_t min_each, F&& body) {
  r.at(name);
  const size_t section_start = r.offset();
  const int32_t n = r.count(min_each, "count");
  if (v.has_section_sizes()) {
    const int32_t size = r.get<int32_t>("byte count");
    if (size < 0 || static_cast<size_t>(size) > r.remaining() ||
        static_cast<uint64_t>(n) * min_each > static_cast<size_t>(size)) {
      r.fail(DecodeErrorKind::kSectionSize, "byte count");
    }
    const size_t start = r.offset();
    body(n);
    if (r.offset() - start != static_cast<size_t>(size)) {
      r.at(name);
      r.fail(DecodeErrorKind::kSectionSize,
             ("byte count " + std::to_string(size) + " but " + std::to_string(r.offset() - start) +
              " bytes of " + "content, section starting at payload byte " +
              std::to_string(section_start))
                 .c_str());
    }
  } else {
    body(n);
  }
}

void read_rigid_body(ByteReader& r, const Version& v, RigidBody& rb) {
  rb.id = r.get<int32_t>("id");
  rb.position_m = r.vec3("position");
  rb.orientation_xyzw = r.quat("orientation");
  if (!v.at_least(3, 0)) {
    const size_t each = v.at_least(2, 0) ? 20 : 12;
    const int32_t n = r.count(each, "marker count");
    rb.marker_positions_m.resize(static_cast<size_t>(n));
    for (auto& m : rb.marker_positions_m) {
      m = r.vec3("marker positions");
    }
    if (v.at_least(2, 0)) {
      rb.marker_ids.resize(static_cast<size_t>(n));
      for (auto& id : rb.marker_ids) {
        id = r.get<int32_t>("marker ids");
      }
      rb.marker_sizes_m.resize(static_cast<size_t>(n));
      for (auto& s : rb.marker_sizes_m) {
        s = r.get<float>("marker sizes");
      }
    } else {
      rb.marker_ids.clear();
      rb.marker_sizes_m.clear();
    }
  } else {
    rb.marker_positions_m.clear();
    rb.marker_ids.clear();
    rb.marker_sizes_m.clear();
  }
  rb.mean_error_m = v.at_least(2, 0) ? r.get<float>("mean error") : 0.0F;
  rb.params = v.at_least(2, 6) ? r.get<int16_t>("params") : int16_t{0};
}

void read_analog(ByteReader& r, const Version& v, const char* name, std::vector<AnalogData>& out) {
  read_section(r, v, name, 8, [&](int32_t n) {
    out.resize(static_cast<size_t>(n));
    for (int32_t i = 0; i < n; ++i) {
      r.at(name, i, n);
      AnalogData& d = out[static_cast<size_t>(i)];
      d.id = r.get<int32_t>("id");
      const int32_t channels = r.count(4, "channel count");
      d.channels.resize(static_cast<size_t>(channels));
      for (auto& ch : d.channels) {
        const int32_t frames = r.count(4, "sample count");
        ch.resize(static_cast<size_t>(frames));
        for (auto& s : ch) {
          s = r.get<float>("samples");
        }
      }
    }
  });
}

void read_frame(ByteReader& r, const Version& v, FrameOfData& f) {
  r.at("frame");
  f.frame_number = r.get<int32_t>("frame number");

  read_section(r, v, "marker sets", 5, [&](int32_t n) {
    f.marker_sets.resize(static_cast<size_t>(n));
    for (int32_t i = 0; i < n; ++i) {
      r.at("marker set", i, n);
      MarkerSet& s = f.marker_sets[static_cast<size_t>(i)];
      r.cstring(s.name, "name");
      const int32_t k = r.count(12, "marker count");
      s.markers_m.resize(static_cast<size_t>(k));
      for (auto& m : s.markers_m) {
        m = r.vec3("markers");
      }
    }
  });

  read_section(r, v, "other markers", 12, [&](int32_t n) {
    f.other_markers_m.resize(static_cast<size_t>(n));
    for (auto& m : f.other_markers_m) {
      m = r.vec3("position");
    }
  });

  read_section(r, v, "rigid bodies", rigid_body_min_bytes(v), [&](int32_t n) {
    f.rigid_bodies.resize(static_cast<size_t>(n));
    for (int32_t i = 0; i < n; ++i) {
      r.at("rigid body", i, n);
      read_rigid_body(r, v, f.rigid_bodies[static_cast<size_t>(i)]);
    }
  });

  f.skeletons.clear();
  if (v.at_least(2, 1)) {
    read_section(r, v, "skeletons", 8, [&](int32_t n) {
      f.skeletons.resize(static_cast<size_t>(n));
      for (int32_t i = 0; i < n; ++i) {
        r.at("skeleton", i, n);
        Skeleton& s = f.skeletons[static_cast<size_t>(i)];
        s.id = r.get<int32_t>("id");
        const int32_t bones = r.count(rigid_body_min_bytes(v), "bone count");
        s.bones.resize(static_cast<size_t>(bones));
        for (int32_t b = 0; b < bones; ++b) {
          r.at("skeleton bone", b, bones);
          // Bones use the rigid body layout of the version, marker arrays included before 3.0
          // (the 2.x SDK sample reads them so; natnet.md §3).
          read_rigid_body(r, v, s.bones[static_cast<size_t>(b)]);
        }
      }
    });
  }

  f.assets.clear();
  if (v.has_section_sizes()) {
    read_section(r, v, "assets", 12, [&](int32_t n) {
      f.assets.resize(static_cast<size_t>(n));
      for (int32_t i = 0; i < n; ++i) {
        r.at("asset", i, n);
        Asset& a = f.assets[static_cast<size_t>(i)];
        a.id = r.get<int32_t>("id");
        const int32_t bodies = r.count(38, "rigid body count");
        a.rigid_bodies.resize(static_cast<size_t>(bodies));
        for (auto& rb : a.rigid_bodies) {
          // AssetRB = the 38-byte 3.x rigid body layout.
          read_rigid_body(r, v, rb);
        }
        const int32_t markers = r.count(26, "marker count");
        a.markers.resize(static_cast<size_t>(markers));
        for (auto& m : a.markers) {
          m.id = r.get<int32_t>("marker id");
          m.position_m = r.vec3("marker position");
          m.size_m = r.get<float>("marker size");
          m.params = r.get<int16_t>("marker params");
          m.residual_m = r.get<float>("marker residual");
        }
      }
    });
  }

  f.labeled_markers.clear();
  if (v.at_least(2, 3)) {
    read_section(r, v, "labeled markers", labeled_marker_min_bytes(v), [&](int32_t n) {
      f.labeled_markers.resize(static_cast<size_t>(n));
      for (int32_t i = 0; i < n; ++i) {
        r.at("labeled marker", i, n);
        LabeledMarker& m = f.labeled_markers[static_cast<size_t>(i)];
        m.id = r.get<int32_t>("id");
        m.position_m = r.vec3("position");
        m.size_m = r.get<float>("size");
        m.params = v.at_least(2, 6) ? r.get<int16_t>("params") : int16_t{0};
        m.residual_m = v.at_least(3, 0) ? r.get<float>("residual") : 0.0F;
      }
    });
  }

  f.force_plates.clear();
  if (v.at_least(2, 9)) {
    read_analog(r, v, "force plates", f.force_plates);
  }
  f.devices.clear();
  if (v.at_least(2, 11)) {
    read_analog(r, v, "devices", f.devices);
  }

  r.at("frame suffix");
  f.legacy_latency = v.at_least(3, 0) ? 0.0F : r.get<float>("latency");
  f.timecode = r.get<uint32_t>("timecode");
  f.timecode_subframe = r.get<uint32_t>("timecode subframe");
  if (v.at_least(2, 7)) {
    f.timestamp_s = r.get<double>("timestamp");
  } else if (v.at_least(2, 6)) {
    f.timestamp_s = r.get<float>("timestamp");
  } else {
    f.timestamp_s = 0.0;
  }
  if (v.at_least(3, 0)) {
    f.camera_mid_exposure_ticks = r.get<uint64_t>("camera mid-exposure stamp");
    f.camera_data_received_ticks = r.get<uint64_t>("camera data received stamp");
    f.transmit_ticks = r.get<uint64_t>("transmit stamp");
  } else {
    f.camera_mid_exposure_ticks = f.camera_data_received_ticks = f.transmit_ticks = 0;
  }
  if (v.has_section_sizes()) {
    f.precision_timestamp_s = r.get<uint32_t>("precision timestamp seconds");
    f.precision_timestamp_fraction = r.get<uint32_t>("precision timestamp fraction");
  } else {
    f.precision_timestamp_s = f.precision_timestamp_fraction = 0;
  }
  f.params = v.at_least(2, 6) ? r.get<int16_t>("frame params") : int16_t{0};
  if (r.get<int32_t>("end-of-data tag") != 0) {
    r.fail(DecodeErrorKind::kBadEndTag, "end-of-data tag is not 0");
  }
  r.expect_end();
}

void read_sender(ByteReader& r, Sender& s) {
  r.at("sender");
  const std::span<const uint8_t> name = r.rest().first(std::min(kSenderNameBytes, r.remaining()));
  if (name.size() < kSenderNameBytes) {
    r.skip(kSenderNameBytes, "name");  // throws kTruncated
  }
  // The field after the first NUL may hold uninitialised bytes (natnet.md §1): ignore them.
  const void* nul = std::memchr(name.data(), 0, name.size());
  if (nul == nullptr) {
    r.fail(DecodeErrorKind::kUnterminatedString, "name");
  }
  s.name.assign(reinterpret_cast<const char*>(name.data()),
                static_cast<size_t>(static_cast<const uint8_t*>(nul) - name.data()));
  r.skip(kSenderNameBytes, "name");
  for (auto& b : s.app_version) {
    b = r.get<uint8_t>("app version");
  }
  s.natnet_version.major = r.get<uint8_t>("NatNet version");
  s.natnet_version.minor = r.get<uint8_t>("NatNet version");
  s.natnet_version.build = r.get<uint8_t>("NatNet version");
  s.natnet_version.revision = r.get<uint8_t>("NatNet version");
}

ServerInfo read_server_info(ByteReader& r) {
  ServerInfo info;
  if (r.remaining() != kSenderBytes && r.remaining() != kServerInfoBytes) {
    r.at("server info");
    r.fail(
        DecodeErrorKind::kBadPayloadSize,
        ("payload of " + std::to_string(r.remaining()) + " bytes (expected 264 or 279)").c_str());
  }
  read_sender(r, info.sender);
  if (r.remaining() > 0) {
    r.at("server info");
    info.has_connection_info = true;
    info.high_res_clock_frequency = r.get<uint64_t>("clock frequency");
    info.data_port = r.get<uint16_t>("data port");
    info.is_multicast = r.get<uint8_t>("multicast flag") != 0;
    for (auto& b : info.multicast_group) {
      b = r.get<uint8_t>("multicast group");
    }
  }
  r.expect_end();
  return info;
}

ConnectRequest read_connect(ByteReader& r) {
  ConnectRequest c;
  if (r.remaining() < kSenderBytes) {
    // Empty, or the 2.x "Ping\0": nothing to learn (natnet.md §2).
    r.skip(r.remaining(), "");
    return c;
  }
  read_sender(r, c.sender);
  c.has_sender = true;
  if (r.remaining() >= 5) {
    r.at("connection options");
    c.has_options = true;
    c.subscribed_data_only = r.get<uint8_t>("subscribed data only") != 0;
    c.requested_version.major = r.get<uint8_t>("bitstream version");
    c.requested_version.minor = r.get<uint8_t>("bitstream version");
    c.requested_version.build = r.get<uint8_t>("bitstream version");
    c.requested_version.revision = r.get<uint8_t>("bitstream version");
  }
  // Real clients pad the connect message (SDK 4.3: 4 spare bytes, Python sample: a NUL);
  // Motive accepts them, so do we.
  r.skip(r.remaining(), "");
  return c;
}

void read_rigid_body_description(ByteReader& r, const Version& v, RigidBodyDescription& d) {
  if (v.at_least(2, 0)) {
    r.cstring(d.name, "name");
  } else {
    d.name.clear();
  }
  d.id = r.get<int32_t>("id");
  d.parent_id = r.get<int32_t>("parent id");
  d.offset_m = r.vec3("offset");
  d.rotation_offset_xyzw = v.at_least(4, 2) ? r.quat("rotation offset") : Quatf{0, 0, 0, 1};
  d.marker_positions_m.clear();
  d.marker_required_labels.clear();
  d.marker_names.clear();
  if (v.at_least(3, 0)) {
    const int32_t n = r.count(v.at_least(4, 0) ? 17 : 16, "marker count");
    d.marker_positions_m.resize(static_cast<size_t>(n));
    for (auto& m : d.marker_positions_m) {
      m = r.vec3("marker positions");
    }
    d.marker_required_labels.resize(static_cast<size_t>(n));
    for (auto& l : d.marker_required_labels) {
      l = r.get<int32_t>("marker required labels");
    }
    if (v.at_least(4, 0)) {
      d.marker_names.resize(static_cast<size_t>(n));
      for (auto& name : d.marker_names) {
        r.cstring(name, "marker names");
      }
    }
  }
}

size_t rigid_body_description_min_bytes(const Version& v) {
  size_t n = 20;  // id, parent, offset
  if (v.at_least(2, 0)) {
    n += 1;
  }
  if (v.at_least(4, 2)) {
    n += 16;
  }
  if (v.at_least(3, 0)) {
    n += 4;
  }
  return n;
}

void read_names(ByteReader& r, std::vector<std::string>& names, const char* field) {
  const int32_t n = r.count(1, field);
  names.resize(static_cast<size_t>(n));
  for (auto& s : names) {
    r.cstring(s, field);
  }
}

ModelDefinitions read_model_definitions(ByteReader& r, const Version& v) {
  ModelDefinitions defs;
  r.at("model definitions");
  const int32_t n = r.count(v.has_section_sizes() ? 8 : 4, "description count");
  for (int32_t i = 0; i < n; ++i) {
    r.at("description", i, n);
    const int32_t type = r.get<int32_t>("type");
    int32_t size = -1;
    size_t start = 0;
    if (v.has_section_sizes()) {
      size = r.get<int32_t>("byte count");
      if (size < 0 || static_cast<size_t>(size) > r.remaining()) {
        r.fail(DecodeErrorKind::kSectionSize, "byte count");
      }
      start = r.offset();
    }
    switch (type) {
      case 0: {
        r.at("marker set description", i, n);
        MarkerSetDescription& d = defs.marker_sets.emplace_back();
        r.cstring(d.name, "name");
        read_names(r, d.marker_names, "marker names");
        break;
      }
      case 1:
        r.at("rigid body description", i, n);
        read_rigid_body_description(r, v, defs.rigid_bodies.emplace_back());
        break;
      case 2: {
        r.at("skeleton description", i, n);
        SkeletonDescription& d = defs.skeletons.emplace_back();
        r.cstring(d.name, "name");
        d.id = r.get<int32_t>("id");
        const int32_t bones = r.count(rigid_body_description_min_bytes(v), "bone count");
        d.bones.resize(static_cast<size_t>(bones));
        for (auto& b : d.bones) {
          read_rigid_body_description(r, v, b);
        }
        break;
      }
      case 3:
        if (!v.at_least(3, 0)) {
          r.fail(DecodeErrorKind::kUnknownDescription, "force plate description before NatNet 3.0");
        } else {
          r.at("force plate description", i, n);
          ForcePlateDescription& d = defs.force_plates.emplace_back();
          d.id = r.get<int32_t>("id");
          r.cstring(d.serial, "serial");
          d.width_m = r.get<float>("width");
          d.length_m = r.get<float>("length");
          d.origin_m = r.vec3("origin");
          for (auto& c : d.calibration_matrix) {
            c = r.get<float>("calibration matrix");
          }
          for (auto& c : d.corners_m) {
            c = r.get<float>("corners");
          }
          d.plate_type = r.get<int32_t>("plate type");
          d.channel_data_type = r.get<int32_t>("channel data type");
          read_names(r, d.channel_names, "channel names");
        }
        break;
      case 4:
        if (!v.at_least(3, 0)) {
          r.fail(DecodeErrorKind::kUnknownDescription, "device description before NatNet 3.0");
        } else {
          r.at("device description", i, n);
          DeviceDescription& d = defs.devices.emplace_back();
          d.id = r.get<int32_t>("id");
          r.cstring(d.name, "name");
          r.cstring(d.serial, "serial");
          d.device_type = r.get<int32_t>("device type");
          d.channel_data_type = r.get<int32_t>("channel data type");
          read_names(r, d.channel_names, "channel names");
        }
        break;
      case 5:
        if (!v.at_least(3, 0)) {
          r.fail(DecodeErrorKind::kUnknownDescription, "camera description before NatNet 3.0");
        } else {
          r.at("camera description", i, n);
          CameraDescription& d = defs.cameras.emplace_back();
          r.cstring(d.name, "name");
          d.position_m = r.vec3("position");
          d.orientation_xyzw = r.quat("orientation");
        }
        break;
      case 6:
        if (!v.has_section_sizes()) {
          r.fail(DecodeErrorKind::kUnknownDescription, "asset description before NatNet 4.1");
        } else {
          r.at("asset description", i, n);
          AssetDescription& d = defs.assets.emplace_back();
          r.cstring(d.name, "name");
          d.asset_type = r.get<int32_t>("asset type");
          d.id = r.get<int32_t>("id");
          const int32_t bodies = r.count(rigid_body_description_min_bytes(v), "rigid body count");
          d.rigid_bodies.resize(static_cast<size_t>(bodies));
          for (auto& b : d.rigid_bodies) {
            read_rigid_body_description(r, v, b);
          }
          const int32_t markers = r.count(23, "marker count");
          d.markers.resize(static_cast<size_t>(markers));
          for (auto& m : d.markers) {
            r.cstring(m.name, "marker name");
            m.id = r.get<int32_t>("marker id");
            m.position_m = r.vec3("marker position");
            m.size_m = r.get<float>("marker size");
            m.params = r.get<int16_t>("marker params");
          }
        }
        break;
      default:
        if (size < 0) {
          r.fail(
              DecodeErrorKind::kUnknownDescription,
              ("type " + std::to_string(type) + " (no byte count before 4.1 to skip it)").c_str());
        }
        r.skip(static_cast<size_t>(size), "unknown description");
        ++defs.skipped_unknown;
        break;
    }
    if (size >= 0 && r.offset() - start != static_cast<size_t>(size)) {
      r.at("description", i, n);
      r.fail(DecodeErrorKind::kSectionSize,
             ("byte count " + std::to_string(size) + " but " + std::to_string(r.offset() - start) +
              " bytes of content")
                 .c_str());
    }
  }
  r.expect_end();
  return defs;
}

void read_text(ByteReader& r, std::string& out, const char* what) {
  r.at(what);
  r.cstring(out, "text");
  r.expect_end();
}

void require_size(ByteReader& r, size_t n, const char* what) {
  if (r.remaining() != n) {
    r.at(what);
    r.fail(DecodeErrorKind::kBadPayloadSize, ("payload of " + std::to_string(r.remaining()) +
                                              " bytes (expected " + std::to_string(n) + ")")
                                                 .c_str());
  }
}

DecodeError check_version(const Version& v) {
  if (!frame_version_supported(v)) {
    return DecodeError{DecodeErrorKind::kUnsupportedVersion, 0,
                       "NatNet version " + v.to_string() +
                           (v.known() ? " is outside 2.0-4.x" : " not known yet (no server info)")};
  }
  return {};
}

template <class F>
DecodeError guarded(F&& f) {
  try {
    f();
  } catch (const Failure& failure) {
    return failure.error;
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Encoding
// ---------------------------------------------------------------------------------------------

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>& out) : out_(out) {}

  template <class T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  void put(const Vec3f& v) { put_bytes(v.data(), 12); }
  void put(const Quatf& q) { put_bytes(q.data(), 16); }
  void put_bytes(const void* p, size_t n) {
    if (n == 0) {
      return;  // an empty string_view's data() may be null, which memcpy must not get (UBSan)
    }
    const size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, p, n);
  }
  void put_cstring(std::string_view s, const char* what) {
    if (s.find('\0') != std::string_view::npos) {
      throw EncodeError(std::string(what) + " contains a NUL character");
    }
    put_bytes(s.data(), s.size());
    put<uint8_t>(0);
  }
  void put_count(size_t n, const char* what) {
    if (n > static_cast<size_t>(std::numeric_limits<int32_t>::max())) {
      throw EncodeError(std::string("too many ") + what);
    }
    put<int32_t>(static_cast<int32_t>(n));
  }
  size_t reserve_i32() {
    const size_t at = out_.size();
    put<int32_t>(0);
    return at;
  }
  void patch_size(size_t at) {
    const int32_t n = static_cast<int32_t>(out_.size() - at - 4);
    std::memcpy(out_.data() + at, &n, 4);
  }
  size_t size() const { return out_.size(); }

 private:
  std::vector<uint8_t>& out_;
};

template <class F>
void write_section(ByteWriter& w, const Version& v, size_t count, const char* what, F&& body) {
  w.put_count(count, what);
  if (v.has_section_sizes()) {
    const size_t at = w.reserve_i32();
    body();
    w.patch_size(at);
  } else {
    body();
  }
}

void write_rigid_body(ByteWriter& w, const Version& v, const RigidBody& rb) {
  w.put(rb.id);
  w.put(rb.position_m);
  w.put(rb.orientation_xyzw);
  if (!v.at_least(3, 0)) {
    const size_t n = rb.marker_positions_m.size();
    if ((!rb.marker_ids.empty() && rb.marker_ids.size() != n) ||
        (!rb.marker_sizes_m.empty() && rb.marker_sizes_m.size() != n)) {
      throw EncodeError("rigid body " + std::to_string(rb.id) +
                        ": marker ids and sizes must be empty or as long as the positions");
    }
    w.put_count(n, "rigid body markers");
    for (const auto& m : rb.marker_positions_m) {
      w.put(m);
    }
    if (v.at_least(2, 0)) {
      for (size_t i = 0; i < n; ++i) {
        w.put<int32_t>(rb.marker_ids.empty() ? 0 : rb.marker_ids[i]);
      }
      for (size_t i = 0; i < n; ++i) {
        w.put<float>(rb.marker_sizes_m.empty() ? 0.0F : rb.marker_sizes_m[i]);
      }
    }
  }
  if (v.at_least(2, 0)) {
    w.put(rb.mean_error_m);
  }
  if (v.at_least(2, 6)) {
    w.put(rb.params);
  }
}

void write_analog(ByteWriter& w, const Version& v, const std::vector<AnalogData>& data,
                  const char* what) {
  write_section(w, v, data.size(), what, [&] {
    for (const auto& d : data) {
      w.put(d.id);
      w.put_count(d.channels.size(), "channels");
      for (const auto& ch : d.channels) {
        w.put_count(ch.size(), "channel samples");
        w.put_bytes(ch.data(), ch.size() * sizeof(float));
      }
    }
  });
}

void write_frame(ByteWriter& w, const Version& v, const FrameOfData& f) {
  w.put(f.frame_number);
  write_section(w, v, f.marker_sets.size(), "marker sets", [&] {
    for (const auto& s : f.marker_sets) {
      w.put_cstring(s.name, "marker set name");
      w.put_count(s.markers_m.size(), "markers");
      for (const auto& m : s.markers_m) {
        w.put(m);
      }
    }
  });
  write_section(w, v, f.other_markers_m.size(), "other markers", [&] {
    for (const auto& m : f.other_markers_m) {
      w.put(m);
    }
  });
  write_section(w, v, f.rigid_bodies.size(), "rigid bodies", [&] {
    for (const auto& rb : f.rigid_bodies) {
      write_rigid_body(w, v, rb);
    }
  });
  if (v.at_least(2, 1)) {
    write_section(w, v, f.skeletons.size(), "skeletons", [&] {
      for (const auto& s : f.skeletons) {
        w.put(s.id);
        w.put_count(s.bones.size(), "bones");
        for (const auto& b : s.bones) {
          write_rigid_body(w, v, b);
        }
      }
    });
  }
  if (v.has_section_sizes()) {
    write_section(w, v, f.assets.size(), "assets", [&] {
      for (const auto& a : f.assets) {
        w.put(a.id);
        w.put_count(a.rigid_bodies.size(), "asset rigid bodies");
        for (const auto& rb : a.rigid_bodies) {
          write_rigid_body(w, v, rb);
        }
        w.put_count(a.markers.size(), "asset markers");
        for (const auto& m : a.markers) {
          w.put(m.id);
          w.put(m.position_m);
          w.put(m.size_m);
          w.put(m.params);
          w.put(m.residual_m);
        }
      }
    });
  }
  if (v.at_least(2, 3)) {
    write_section(w, v, f.labeled_markers.size(), "labeled markers", [&] {
      for (const auto& m : f.labeled_markers) {
        w.put(m.id);
        w.put(m.position_m);
        w.put(m.size_m);
        if (v.at_least(2, 6)) {
          w.put(m.params);
        }
        if (v.at_least(3, 0)) {
          w.put(m.residual_m);
        }
      }
    });
  }
  if (v.at_least(2, 9)) {
    write_analog(w, v, f.force_plates, "force plates");
  }
  if (v.at_least(2, 11)) {
    write_analog(w, v, f.devices, "devices");
  }
  if (!v.at_least(3, 0)) {
    w.put(f.legacy_latency);
  }
  w.put(f.timecode);
  w.put(f.timecode_subframe);
  if (v.at_least(2, 7)) {
    w.put(f.timestamp_s);
  } else if (v.at_least(2, 6)) {
    w.put(static_cast<float>(f.timestamp_s));
  }
  if (v.at_least(3, 0)) {
    w.put(f.camera_mid_exposure_ticks);
    w.put(f.camera_data_received_ticks);
    w.put(f.transmit_ticks);
  }
  if (v.has_section_sizes()) {
    w.put(f.precision_timestamp_s);
    w.put(f.precision_timestamp_fraction);
  }
  if (v.at_least(2, 6)) {
    w.put(f.params);
  }
  w.put<int32_t>(0);  // end-of-data tag
}

void write_sender(ByteWriter& w, const Sender& s) {
  if (s.name.size() >= kSenderNameBytes) {
    throw EncodeError("sender name longer than 255 characters");
  }
  if (s.name.find('\0') != std::string::npos) {
    throw EncodeError("sender name contains a NUL character");
  }
  std::array<char, kSenderNameBytes> name{};
  std::memcpy(name.data(), s.name.data(), s.name.size());
  w.put_bytes(name.data(), name.size());
  w.put_bytes(s.app_version.data(), 4);
  w.put(s.natnet_version.major);
  w.put(s.natnet_version.minor);
  w.put(s.natnet_version.build);
  w.put(s.natnet_version.revision);
}

void write_names(ByteWriter& w, const std::vector<std::string>& names, const char* what) {
  w.put_count(names.size(), what);
  for (const auto& n : names) {
    w.put_cstring(n, what);
  }
}

void write_rigid_body_description(ByteWriter& w, const Version& v, const RigidBodyDescription& d) {
  if (v.at_least(2, 0)) {
    w.put_cstring(d.name, "rigid body name");
  }
  w.put(d.id);
  w.put(d.parent_id);
  w.put(d.offset_m);
  if (v.at_least(4, 2)) {
    w.put(d.rotation_offset_xyzw);
  }
  if (v.at_least(3, 0)) {
    const size_t n = d.marker_positions_m.size();
    if ((!d.marker_required_labels.empty() && d.marker_required_labels.size() != n) ||
        (!d.marker_names.empty() && d.marker_names.size() != n)) {
      throw EncodeError("rigid body description " + std::to_string(d.id) +
                        ": marker labels and names must be empty or one per marker");
    }
    w.put_count(n, "rigid body description markers");
    for (const auto& m : d.marker_positions_m) {
      w.put(m);
    }
    for (size_t i = 0; i < n; ++i) {
      w.put<int32_t>(d.marker_required_labels.empty() ? 0 : d.marker_required_labels[i]);
    }
    if (v.at_least(4, 0)) {
      for (size_t i = 0; i < n; ++i) {
        w.put_cstring(d.marker_names.empty() ? std::string_view() : d.marker_names[i],
                      "marker name");
      }
    }
  }
}

void write_model_definitions(ByteWriter& w, const Version& v, const ModelDefinitions& raw) {
  const ModelDefinitions d = normalized(raw, v);
  const size_t n = d.marker_sets.size() + d.rigid_bodies.size() + d.skeletons.size() +
                   d.force_plates.size() + d.devices.size() + d.cameras.size() + d.assets.size();
  w.put_count(n, "descriptions");
  auto each = [&](int32_t type, auto&& body) {
    w.put(type);
    if (v.has_section_sizes()) {
      const size_t at = w.reserve_i32();
      body();
      w.patch_size(at);
    } else {
      body();
    }
  };
  for (const auto& s : d.marker_sets) {
    each(0, [&] {
      w.put_cstring(s.name, "marker set name");
      write_names(w, s.marker_names, "marker names");
    });
  }
  for (const auto& rb : d.rigid_bodies) {
    each(1, [&] { write_rigid_body_description(w, v, rb); });
  }
  for (const auto& s : d.skeletons) {
    each(2, [&] {
      w.put_cstring(s.name, "skeleton name");
      w.put(s.id);
      w.put_count(s.bones.size(), "bones");
      for (const auto& b : s.bones) {
        write_rigid_body_description(w, v, b);
      }
    });
  }
  for (const auto& p : d.force_plates) {
    each(3, [&] {
      w.put(p.id);
      w.put_cstring(p.serial, "force plate serial");
      w.put(p.width_m);
      w.put(p.length_m);
      w.put(p.origin_m);
      w.put_bytes(p.calibration_matrix.data(), sizeof(p.calibration_matrix));
      w.put_bytes(p.corners_m.data(), sizeof(p.corners_m));
      w.put(p.plate_type);
      w.put(p.channel_data_type);
      write_names(w, p.channel_names, "channel names");
    });
  }
  for (const auto& dev : d.devices) {
    each(4, [&] {
      w.put(dev.id);
      w.put_cstring(dev.name, "device name");
      w.put_cstring(dev.serial, "device serial");
      w.put(dev.device_type);
      w.put(dev.channel_data_type);
      write_names(w, dev.channel_names, "channel names");
    });
  }
  for (const auto& c : d.cameras) {
    each(5, [&] {
      w.put_cstring(c.name, "camera name");
      w.put(c.position_m);
      w.put(c.orientation_xyzw);
    });
  }
  for (const auto& a : d.assets) {
    each(6, [&] {
      w.put_cstring(a.name, "asset name");
      w.put(a.asset_type);
      w.put(a.id);
      w.put_count(a.rigid_bodies.size(), "asset rigid bodies");
      for (const auto& b : a.rigid_bodies) {
        write_rigid_body_description(w, v, b);
      }
      w.put_count(a.markers.size(), "asset markers");
      for (const auto& m : a.markers) {
        w.put_cstring(m.name, "asset marker name");
        w.put(m.id);
        w.put(m.position_m);
        w.put(m.size_m);
        w.put(m.params);
      }
    });
  }
}

void begin(std::vector<uint8_t>& out, MessageId id) {
  out.clear();
  ByteWriter w(out);
  w.put(static_cast<uint16_t>(id));
  w.put<uint16_t>(0);
}

void finish(std::vector<uint8_t>& out) {
  const size_t payload = out.size() - kHeaderBytes;
  if (payload > kMaxPayloadBytes) {
    throw EncodeError("message payload of " + std::to_string(payload) + " bytes exceeds the " +
                      std::to_string(kMaxPayloadBytes) + "-byte NatNet limit");
  }
  const auto n = static_cast<uint16_t>(payload);
  std::memcpy(out.data() + 2, &n, 2);
}

template <class T>
const T& body_as(const Message& m) {
  const T* p = std::get_if<T>(&m.body);
  if (p == nullptr) {
    throw EncodeError(std::string("message ") + to_string(m.id) + " has a body of the wrong type");
  }
  return *p;
}

void normalize_rigid_body(RigidBody& rb, const Version& v, bool asset) {
  if (asset || v.at_least(3, 0)) {
    rb.marker_positions_m.clear();
    rb.marker_ids.clear();
    rb.marker_sizes_m.clear();
  } else if (!v.at_least(2, 0)) {
    rb.marker_ids.clear();
    rb.marker_sizes_m.clear();
  } else {
    rb.marker_ids.resize(rb.marker_positions_m.size(), 0);
    rb.marker_sizes_m.resize(rb.marker_positions_m.size(), 0.0F);
  }
  if (!v.at_least(2, 0)) {
    rb.mean_error_m = 0.0F;
  }
  if (!v.at_least(2, 6)) {
    rb.params = 0;
  }
}

void normalize_description(RigidBodyDescription& d, const Version& v) {
  if (!v.at_least(2, 0)) {
    d.name.clear();
  }
  if (!v.at_least(4, 2)) {
    d.rotation_offset_xyzw = {0, 0, 0, 1};
  }
  if (!v.at_least(3, 0)) {
    d.marker_positions_m.clear();
    d.marker_required_labels.clear();
    d.marker_names.clear();
    return;
  }
  d.marker_required_labels.resize(d.marker_positions_m.size(), 0);
  if (v.at_least(4, 0)) {
    d.marker_names.resize(d.marker_positions_m.size());
  } else {
    d.marker_names.clear();
  }
}

}  // namespace

// -------------------------------------------------------------------------------------------------

const char* to_string(MessageId id) {
  switch (id) {
    case MessageId::kConnect:
      return "connect";
    case MessageId::kServerInfo:
      return "server_info";
    case MessageId::kRequest:
      return "request";
    case MessageId::kResponse:
      return "response";
    case MessageId::kRequestModelDef:
      return "request_model_definitions";
    case MessageId::kModelDef:
      return "model_definitions";
    case MessageId::kRequestFrameOfData:
      return "request_frame_of_data";
    case MessageId::kFrameOfData:
      return "frame_of_data";
    case MessageId::kMessageString:
      return "message_string";
    case MessageId::kDisconnect:
      return "disconnect";
    case MessageId::kKeepAlive:
      return "keep_alive";
    case MessageId::kDisconnectByTimeout:
      return "disconnect_by_timeout";
    case MessageId::kEchoRequest:
      return "echo_request";
    case MessageId::kEchoResponse:
      return "echo_response";
    case MessageId::kDiscovery:
      return "discovery";
    case MessageId::kUnrecognizedRequest:
      return "unrecognized_request";
  }
  return "unknown";
}

const char* to_string(DecodeErrorKind kind) {
  switch (kind) {
    case DecodeErrorKind::kNone:
      return "none";
    case DecodeErrorKind::kTooShort:
      return "too_short";
    case DecodeErrorKind::kLengthMismatch:
      return "length_mismatch";
    case DecodeErrorKind::kTruncated:
      return "truncated";
    case DecodeErrorKind::kBadCount:
      return "bad_count";
    case DecodeErrorKind::kUnterminatedString:
      return "unterminated_string";
    case DecodeErrorKind::kSectionSize:
      return "section_size";
    case DecodeErrorKind::kBadEndTag:
      return "bad_end_tag";
    case DecodeErrorKind::kTrailingBytes:
      return "trailing_bytes";
    case DecodeErrorKind::kBadPayloadSize:
      return "bad_payload_size";
    case DecodeErrorKind::kUnknownMessage:
      return "unknown_message";
    case DecodeErrorKind::kUnknownDescription:
      return "unknown_description";
    case DecodeErrorKind::kUnsupportedVersion:
      return "unsupported_version";
  }
  return "unknown";
}

std::string DecodeError::message() const {
  std::string s = std::string(to_string(kind)) + " at byte " + std::to_string(offset);
  if (!detail.empty()) {
    s += " (" + detail + ")";
  }
  return s;
}

std::optional<Version> Version::parse(std::string_view text) {
  std::array<int, 4> parts{0, 0, 0, 0};
  size_t n = 0;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  while (p < end && n < 4) {
    int value = 0;
    const auto res = std::from_chars(p, end, value);
    if (res.ec != std::errc() || value < 0 || value > 255) {
      return std::nullopt;
    }
    parts[n++] = value;
    p = res.ptr;
    if (p == end) {
      break;
    }
    if (*p != '.') {
      return std::nullopt;
    }
    ++p;
    if (p == end) {
      return std::nullopt;
    }
  }
  if (p != end || (n != 2 && n != 4)) {
    return std::nullopt;
  }
  return Version{static_cast<uint8_t>(parts[0]), static_cast<uint8_t>(parts[1]),
                 static_cast<uint8_t>(parts[2]), static_cast<uint8_t>(parts[3])};
}

std::string Version::to_string() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build) + "." +
         std::to_string(revision);
}

bool frame_version_supported(const Version& v) {
  return v.at_least(2, 0) && v.major < 5;
}

const RigidBodyDescription* ModelDefinitions::find_rigid_body(int32_t id) const {
  for (const auto& rb : rigid_bodies) {
    if (rb.id == id) {
      return &rb;
    }
  }
  return nullptr;
}

int32_t Response::as_int32() const {
  int32_t v = 0;
  std::memcpy(&v, value.data(), 4);
  return v;
}

float Response::as_float() const {
  float v = 0;
  std::memcpy(&v, value.data(), 4);
  return v;
}

Response Response::from_float(float v) {
  Response r;
  std::memcpy(r.value.data(), &v, 4);
  return r;
}

Response Response::from_int32(int32_t v) {
  Response r;
  std::memcpy(r.value.data(), &v, 4);
  return r;
}

DecodeError decode_header(std::span<const uint8_t> datagram, MessageId& id,
                          uint16_t& payload_bytes) {
  if (datagram.size() < kHeaderBytes) {
    return DecodeError{DecodeErrorKind::kTooShort, datagram.size(),
                       "datagram of " + std::to_string(datagram.size()) + " bytes"};
  }
  uint16_t raw_id = 0;
  std::memcpy(&raw_id, datagram.data(), 2);
  std::memcpy(&payload_bytes, datagram.data() + 2, 2);
  id = static_cast<MessageId>(raw_id);
  if (datagram.size() != kHeaderBytes + payload_bytes) {
    return DecodeError{DecodeErrorKind::kLengthMismatch, 2,
                       "header says " + std::to_string(payload_bytes) +
                           " payload bytes, datagram has " +
                           std::to_string(datagram.size() - kHeaderBytes)};
  }
  return {};
}

DecodeError decode_frame(std::span<const uint8_t> datagram, const Version& version,
                         FrameOfData& out) {
  MessageId id{};
  uint16_t n = 0;
  if (DecodeError e = decode_header(datagram, id, n)) {
    return e;
  }
  if (id != MessageId::kFrameOfData) {
    return DecodeError{DecodeErrorKind::kUnknownMessage, 0,
                       "message id " + std::to_string(static_cast<int>(id)) + " is not a frame"};
  }
  if (DecodeError e = check_version(version)) {
    return e;
  }
  return guarded([&] {
    ByteReader r(datagram.subspan(kHeaderBytes), kHeaderBytes);
    read_frame(r, version, out);
  });
}

DecodeError decode(std::span<const uint8_t> datagram, const Version& version, Message& out) {
  MessageId id{};
  uint16_t n = 0;
  if (DecodeError e = decode_header(datagram, id, n)) {
    return e;
  }
  out.id = id;
  ByteReader r(datagram.subspan(kHeaderBytes), kHeaderBytes);
  switch (id) {
    case MessageId::kConnect:
    case MessageId::kDiscovery:
      return guarded([&] { out.body = read_connect(r); });
    case MessageId::kServerInfo:
      return guarded([&] { out.body = read_server_info(r); });
    case MessageId::kRequest:
      return guarded([&] {
        Request req;
        read_text(r, req.command, "request");
        out.body = std::move(req);
      });
    case MessageId::kResponse:
      return guarded([&] {
        Response resp;
        if (r.remaining() == 4) {
          for (auto& b : resp.value) {
            b = r.get<uint8_t>("value");
          }
        } else {
          resp.is_text = true;
          read_text(r, resp.text, "response");
        }
        out.body = std::move(resp);
      });
    case MessageId::kRequestModelDef:
    case MessageId::kRequestFrameOfData:
    case MessageId::kDisconnect:
    case MessageId::kKeepAlive:
      return guarded([&] {
        require_size(r, 0, to_string(id));
        out.body = Empty{};
      });
    case MessageId::kModelDef:
      if (DecodeError e = check_version(version)) {
        return e;
      }
      return guarded([&] { out.body = read_model_definitions(r, version); });
    case MessageId::kFrameOfData: {
      if (DecodeError e = check_version(version)) {
        return e;
      }
      FrameOfData frame;
      DecodeError e = guarded([&] { read_frame(r, version, frame); });
      if (!e) {
        out.body = std::move(frame);
      }
      return e;
    }
    case MessageId::kMessageString:
      return guarded([&] {
        MessageString s;
        read_text(r, s.text, "message string");
        out.body = std::move(s);
      });
    case MessageId::kEchoRequest:
      return guarded([&] {
        require_size(r, 8, "echo request");
        out.body = EchoRequest{r.get<uint64_t>("client stamp")};
      });
    case MessageId::kEchoResponse:
      return guarded([&] {
        require_size(r, 16, "echo response");
        EchoResponse e;
        e.client_stamp = r.get<uint64_t>("client stamp");
        e.server_ticks = r.get<uint64_t>("server ticks");
        out.body = e;
      });
    case MessageId::kDisconnectByTimeout:
    case MessageId::kUnrecognizedRequest: {
      const auto rest = r.rest();
      out.body = Opaque{std::vector<uint8_t>(rest.begin(), rest.end())};
      return {};
    }
  }
  return DecodeError{DecodeErrorKind::kUnknownMessage, 0,
                     "message id " + std::to_string(static_cast<int>(id))};
}

void encode_frame(const FrameOfData& frame, const Version& version, std::vector<uint8_t>& out) {
  if (!frame_version_supported(version)) {
    throw EncodeError("cannot encode a frame for NatNet " + version.to_string());
  }
  begin(out, MessageId::kFrameOfData);
  ByteWriter w(out);
  write_frame(w, version, frame);
  finish(out);
}

void encode(const Message& m, const Version& version, std::vector<uint8_t>& out) {
  if (m.id == MessageId::kFrameOfData) {
    encode_frame(body_as<FrameOfData>(m), version, out);
    return;
  }
  begin(out, m.id);
  ByteWriter w(out);
  switch (m.id) {
    case MessageId::kConnect:
    case MessageId::kDiscovery: {
      const auto& c = body_as<ConnectRequest>(m);
      if (c.has_sender) {
        write_sender(w, c.sender);
        if (c.has_options) {
          w.put<uint8_t>(c.subscribed_data_only ? 1 : 0);
          w.put(c.requested_version.major);
          w.put(c.requested_version.minor);
          w.put(c.requested_version.build);
          w.put(c.requested_version.revision);
        }
      }
      break;
    }
    case MessageId::kServerInfo: {
      const auto& s = body_as<ServerInfo>(m);
      write_sender(w, s.sender);
      if (s.has_connection_info) {
        w.put(s.high_res_clock_frequency);
        w.put(s.data_port);
        w.put<uint8_t>(s.is_multicast ? 1 : 0);
        w.put_bytes(s.multicast_group.data(), 4);
      }
      break;
    }
    case MessageId::kRequest:
      w.put_cstring(body_as<Request>(m).command, "request");
      break;
    case MessageId::kResponse: {
      const auto& r = body_as<Response>(m);
      if (r.is_text) {
        if (r.text.size() == 3) {
          throw EncodeError("a 3-character text response is indistinguishable from a 4-byte value");
        }
        w.put_cstring(r.text, "response");
      } else {
        w.put_bytes(r.value.data(), 4);
      }
      break;
    }
    case MessageId::kRequestModelDef:
    case MessageId::kRequestFrameOfData:
    case MessageId::kDisconnect:
    case MessageId::kKeepAlive:
      (void)body_as<Empty>(m);
      break;
    case MessageId::kModelDef:
      if (!frame_version_supported(version)) {
        throw EncodeError("cannot encode model definitions for NatNet " + version.to_string());
      }
      write_model_definitions(w, version, body_as<ModelDefinitions>(m));
      break;
    case MessageId::kMessageString:
      w.put_cstring(body_as<MessageString>(m).text, "message string");
      break;
    case MessageId::kEchoRequest:
      w.put(body_as<EchoRequest>(m).client_stamp);
      break;
    case MessageId::kEchoResponse: {
      const auto& e = body_as<EchoResponse>(m);
      w.put(e.client_stamp);
      w.put(e.server_ticks);
      break;
    }
    case MessageId::kDisconnectByTimeout:
    case MessageId::kUnrecognizedRequest: {
      const auto& o = body_as<Opaque>(m);
      w.put_bytes(o.payload.data(), o.payload.size());
      break;
    }
    case MessageId::kFrameOfData:
      break;  // handled above
    default:
      throw EncodeError("unknown message id " + std::to_string(static_cast<int>(m.id)));
  }
  finish(out);
}

std::vector<uint8_t> encode(const Message& message, const Version& version) {
  std::vector<uint8_t> out;
  encode(message, version, out);
  return out;
}

FrameOfData normalized(FrameOfData f, const Version& v) {
  for (auto& rb : f.rigid_bodies) {
    normalize_rigid_body(rb, v, false);
  }
  if (!v.at_least(2, 1)) {
    f.skeletons.clear();
  }
  for (auto& s : f.skeletons) {
    for (auto& b : s.bones) {
      normalize_rigid_body(b, v, false);
    }
  }
  if (!v.has_section_sizes()) {
    f.assets.clear();
  }
  for (auto& a : f.assets) {
    for (auto& rb : a.rigid_bodies) {
      normalize_rigid_body(rb, v, true);
    }
  }
  if (!v.at_least(2, 3)) {
    f.labeled_markers.clear();
  }
  for (auto& m : f.labeled_markers) {
    if (!v.at_least(2, 6)) {
      m.params = 0;
    }
    if (!v.at_least(3, 0)) {
      m.residual_m = 0.0F;
    }
  }
  if (!v.at_least(2, 9)) {
    f.force_plates.clear();
  }
  if (!v.at_least(2, 11)) {
    f.devices.clear();
  }
  if (v.at_least(3, 0)) {
    f.legacy_latency = 0.0F;
  }
  if (!v.at_least(2, 6)) {
    f.timestamp_s = 0.0;
  } else if (!v.at_least(2, 7)) {
    f.timestamp_s = static_cast<float>(f.timestamp_s);
  }
  if (!v.at_least(3, 0)) {
    f.camera_mid_exposure_ticks = f.camera_data_received_ticks = f.transmit_ticks = 0;
  }
  if (!v.has_section_sizes()) {
    f.precision_timestamp_s = f.precision_timestamp_fraction = 0;
  }
  if (!v.at_least(2, 6)) {
    f.params = 0;
  }
  return f;
}

ModelDefinitions normalized(ModelDefinitions d, const Version& v) {
  for (auto& rb : d.rigid_bodies) {
    normalize_description(rb, v);
  }
  for (auto& s : d.skeletons) {
    for (auto& b : s.bones) {
      normalize_description(b, v);
    }
  }
  if (!v.at_least(3, 0)) {
    d.force_plates.clear();
    d.devices.clear();
    d.cameras.clear();
  }
  if (!v.has_section_sizes()) {
    d.assets.clear();
  }
  for (auto& a : d.assets) {
    for (auto& b : a.rigid_bodies) {
      normalize_description(b, v);
    }
  }
  d.skipped_unknown = 0;
  return d;
}

}  // namespace airpath::mocap::natnet
