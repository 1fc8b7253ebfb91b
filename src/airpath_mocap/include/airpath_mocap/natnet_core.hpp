// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_MOCAP__NATNET_CORE_HPP_
#define AIRPATH_MOCAP__NATNET_CORE_HPP_

#include <array>
#include <compare>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

/// NatNet wire format (OptiTrack Motive's data stream), versions 2.0 to 4.x, as plain data and a
/// pure codec: no sockets, no DDS. Layouts follow ../shared/reference/natnet.md (§1-§4), which
/// restates the official SDK samples and real captures.
///
/// Positions are in Motive's own frame (metres, Y up by default) exactly as on the wire; the
/// conversion to the Z-up map frame is done once, by the client (frames_core.hpp).
namespace airpath::mocap::natnet {

/// Message ids (NatNetTypes.h 3.x/4.x; natnet.md §1).
enum class MessageId : uint16_t {
  kConnect = 0,
  kServerInfo = 1,
  kRequest = 2,
  kResponse = 3,
  kRequestModelDef = 4,
  kModelDef = 5,
  kRequestFrameOfData = 6,
  kFrameOfData = 7,
  kMessageString = 8,
  kDisconnect = 9,
  kKeepAlive = 10,
  kDisconnectByTimeout = 11,
  kEchoRequest = 12,
  kEchoResponse = 13,
  kDiscovery = 14,
  kUnrecognizedRequest = 100,
};

/// Name used in JSON output ("server_info", "frame_of_data", ...); "unknown" otherwise.
const char* to_string(MessageId id);

inline constexpr uint16_t kCommandPort = 1510;
inline constexpr uint16_t kDataPort = 1511;
inline constexpr std::string_view kDefaultMulticastGroup = "239.255.42.99";
inline constexpr size_t kHeaderBytes = 4;
/// Largest payload: 65535 - 20 (IP) - 8 (UDP) - 4 (NatNet header) (SDK 4.x MAX_PACKETSIZE).
inline constexpr size_t kMaxPayloadBytes = 65503;
/// Fixed name field of sSender.
inline constexpr size_t kSenderNameBytes = 256;
/// sSender (<= 2.x server info, connect): name + app version + NatNet version.
inline constexpr size_t kSenderBytes = 264;
/// sSender_Server (>= 3.0 server info): sSender + clock, data port, multicast flag and group.
inline constexpr size_t kServerInfoBytes = 279;

/// A NatNet protocol version major.minor.build.revision.
struct Version {
  uint8_t major = 0;
  uint8_t minor = 0;
  uint8_t build = 0;
  uint8_t revision = 0;

  constexpr bool at_least(int ma, int mi) const {
    return major > ma || (major == ma && minor >= mi);
  }
  /// Section byte counts, assets and precision stamps: (major == 4 && minor > 0) || major > 4.
  constexpr bool has_section_sizes() const { return at_least(4, 1); }
  constexpr bool known() const { return major != 0 || minor != 0; }
  auto operator<=>(const Version&) const = default;

  /// "2.9", "4.1" or "4.1.0.0"; nullopt for anything else.
  static std::optional<Version> parse(std::string_view text);
  /// "4.1.0.0".
  std::string to_string() const;
};

/// The frame layouts this codec implements (2.0 through 4.x).
bool frame_version_supported(const Version& v);

using Vec3f = std::array<float, 3>;
using Quatf = std::array<float, 4>;  // x, y, z, w

/// sSender: who sent a connect or server-info message.
struct Sender {
  std::string name;                      ///< up to the first NUL of the 256-byte field
  std::array<uint8_t, 4> app_version{};  ///< e.g. Motive 3.1.0.0
  Version natnet_version;
  bool operator==(const Sender&) const = default;
};

/// NAT_SERVERINFO: sSender (264 B) before NatNet 3.0, sSender_Server (279 B) from 3.0.
struct ServerInfo {
  Sender sender;
  bool has_connection_info = false;       ///< the 279-byte form
  uint64_t high_res_clock_frequency = 0;  ///< ticks per second of the camera time stamps
  uint16_t data_port = 0;
  bool is_multicast = false;
  std::array<uint8_t, 4> multicast_group{};
  bool operator==(const ServerInfo&) const = default;
};

/// NAT_CONNECT or NAT_DISCOVERY: empty, an opaque "Ping", sSender, or sSender plus
/// sConnectionOptions (natnet.md §2).
struct ConnectRequest {
  bool has_sender = false;
  Sender sender;
  bool has_options = false;
  bool subscribed_data_only = false;
  Version requested_version;  ///< 0.0.0.0: the server's latest
  bool operator==(const ConnectRequest&) const = default;
};

struct MarkerSet {
  std::string name;
  std::vector<Vec3f> markers_m;
  bool operator==(const MarkerSet&) const = default;
};

/// One rigid body (also a skeleton bone) of a frame.
struct RigidBody {
  int32_t id = 0;  ///< streaming id; bones: skeletonId << 16 | boneId
  Vec3f position_m{};
  Quatf orientation_xyzw{0.0F, 0.0F, 0.0F, 1.0F};
  // Before NatNet 3.0 only (marker data moved to the model definition in 3.0); ids and sizes
  // from 2.0, each as long as marker_positions_m.
  std::vector<Vec3f> marker_positions_m;
  std::vector<int32_t> marker_ids;
  std::vector<float> marker_sizes_m;
  float mean_error_m = 0.0F;  ///< from 2.0
  int16_t params = 0;         ///< from 2.6; bit 0 = tracking valid

  bool tracking_valid() const { return (params & 0x01) != 0; }
  bool operator==(const RigidBody&) const = default;
};

struct Skeleton {
  int32_t id = 0;
  std::vector<RigidBody> bones;
  bool operator==(const Skeleton&) const = default;
};

/// A marker of an asset (4.1+), 26 bytes on the wire.
struct AssetMarker {
  int32_t id = 0;
  Vec3f position_m{};
  float size_m = 0.0F;
  int16_t params = 0;
  float residual_m = 0.0F;
  bool operator==(const AssetMarker&) const = default;
};

/// An asset (4.1+): rigid bodies in the 38-byte 3.x layout plus markers.
struct Asset {
  int32_t id = 0;
  std::vector<RigidBody> rigid_bodies;
  std::vector<AssetMarker> markers;
  bool operator==(const Asset&) const = default;
};

/// A labeled marker; id = model id << 16 | marker id.
struct LabeledMarker {
  int32_t id = 0;
  Vec3f position_m{};
  float size_m = 0.0F;
  int16_t params = 0;       ///< from 2.6: 0x01 occluded, 0x02 point cloud solved, 0x04 model solved
  float residual_m = 0.0F;  ///< from 3.0

  int32_t model_id() const { return static_cast<int32_t>(static_cast<uint32_t>(id) >> 16); }
  int32_t marker_id() const { return id & 0xFFFF; }
  bool operator==(const LabeledMarker&) const = default;
};

/// Force plate (2.9+) or analog device (2.11+) data: per channel, the samples of this frame.
struct AnalogData {
  int32_t id = 0;
  std::vector<std::vector<float>> channels;
  bool operator==(const AnalogData&) const = default;
};

/// NAT_FRAMEOFDATA (natnet.md §3).
struct FrameOfData {
  int32_t frame_number = 0;
  std::vector<MarkerSet> marker_sets;
  std::vector<Vec3f> other_markers_m;  ///< legacy unlabeled markers
  std::vector<RigidBody> rigid_bodies;
  std::vector<Skeleton> skeletons;             ///< 2.1+
  std::vector<Asset> assets;                   ///< 4.1+
  std::vector<LabeledMarker> labeled_markers;  ///< 2.3+
  std::vector<AnalogData> force_plates;        ///< 2.9+
  std::vector<AnalogData> devices;             ///< 2.11+
  /// Before 3.0 only. Named "latency" in the SDK, but in 2.7/2.9 captures it equals the
  /// timestamp (natnet.md §6.2), so it is kept raw and never used as a latency.
  float legacy_latency = 0.0F;
  uint32_t timecode = 0;  ///< SMPTE hh << 24 | mm << 16 | ss << 8 | ff
  uint32_t timecode_subframe = 0;
  double timestamp_s = 0.0;  ///< seconds since Motive started; absent < 2.6, float32 in 2.6
  // 3.0+: host high-resolution clock ticks (ServerInfo::high_res_clock_frequency per second).
  uint64_t camera_mid_exposure_ticks = 0;
  uint64_t camera_data_received_ticks = 0;
  uint64_t transmit_ticks = 0;
  // 4.1+: PTP precision time stamp (0 when the system has none).
  uint32_t precision_timestamp_s = 0;
  uint32_t precision_timestamp_fraction = 0;
  /// 2.6+: bit0 recording, bit1 tracked models changed, bit2 edit mode, bit3 bitstream changed.
  int16_t params = 0;

  bool tracked_models_changed() const { return (params & 0x02) != 0; }
  bool operator==(const FrameOfData&) const = default;
};

/// The descriptions of NAT_MODELDEF (natnet.md §4).
struct MarkerSetDescription {
  std::string name;
  std::vector<std::string> marker_names;
  bool operator==(const MarkerSetDescription&) const = default;
};

struct RigidBodyDescription {
  std::string name;  ///< 2.0+
  int32_t id = 0;
  int32_t parent_id = -1;
  Vec3f offset_m{};
  Quatf rotation_offset_xyzw{0.0F, 0.0F, 0.0F, 1.0F};  ///< 4.2+
  std::vector<Vec3f> marker_positions_m;               ///< 3.0+, body frame
  std::vector<int32_t> marker_required_labels;         ///< 3.0+, one per marker
  std::vector<std::string> marker_names;               ///< 4.0+, one per marker
  bool operator==(const RigidBodyDescription&) const = default;
};

struct SkeletonDescription {
  std::string name;
  int32_t id = 0;
  std::vector<RigidBodyDescription> bones;
  bool operator==(const SkeletonDescription&) const = default;
};

/// 3.0+ (the layout of older force plate descriptions is not published).
struct ForcePlateDescription {
  int32_t id = 0;
  std::string serial;
  float width_m = 0.0F;
  float length_m = 0.0F;
  Vec3f origin_m{};
  std::array<float, 144> calibration_matrix{};  ///< 12 x 12, row-major
  std::array<float, 12> corners_m{};            ///< 4 x 3
  int32_t plate_type = 0;
  int32_t channel_data_type = 0;
  std::vector<std::string> channel_names;
  bool operator==(const ForcePlateDescription&) const = default;
};

/// 3.0+.
struct DeviceDescription {
  int32_t id = 0;
  std::string name;
  std::string serial;
  int32_t device_type = 0;
  int32_t channel_data_type = 0;
  std::vector<std::string> channel_names;
  bool operator==(const DeviceDescription&) const = default;
};

/// 3.0+.
struct CameraDescription {
  std::string name;
  Vec3f position_m{};
  Quatf orientation_xyzw{0.0F, 0.0F, 0.0F, 1.0F};
  bool operator==(const CameraDescription&) const = default;
};

struct AssetMarkerDescription {
  std::string name;
  int32_t id = 0;
  Vec3f position_m{};
  float size_m = 0.0F;
  int16_t params = 0;
  bool operator==(const AssetMarkerDescription&) const = default;
};

/// 4.1+.
struct AssetDescription {
  std::string name;
  int32_t asset_type = 0;
  int32_t id = 0;
  std::vector<RigidBodyDescription> rigid_bodies;
  std::vector<AssetMarkerDescription> markers;
  bool operator==(const AssetDescription&) const = default;
};

/// NAT_MODELDEF, grouped by type (the encoder writes them in this order).
struct ModelDefinitions {
  std::vector<MarkerSetDescription> marker_sets;
  std::vector<RigidBodyDescription> rigid_bodies;
  std::vector<SkeletonDescription> skeletons;
  std::vector<ForcePlateDescription> force_plates;
  std::vector<DeviceDescription> devices;
  std::vector<CameraDescription> cameras;
  std::vector<AssetDescription> assets;
  /// 4.1+: descriptions of unknown type skipped by their byte count.
  uint32_t skipped_unknown = 0;

  /// The rigid body description with 'id', or nullptr.
  const RigidBodyDescription* find_rigid_body(int32_t id) const;
  bool operator==(const ModelDefinitions&) const = default;
};

/// NAT_REQUEST: an ASCII command such as "FrameRate".
struct Request {
  std::string command;
  bool operator==(const Request&) const = default;
};

/// NAT_RESPONSE: 4 bytes (int32 or float32, depending on the command) or a string.
struct Response {
  bool is_text = false;
  std::string text;
  std::array<uint8_t, 4> value{};

  int32_t as_int32() const;
  float as_float() const;
  static Response from_float(float v);
  static Response from_int32(int32_t v);
  bool operator==(const Response&) const = default;
};

struct MessageString {
  std::string text;
  bool operator==(const MessageString&) const = default;
};

struct EchoRequest {
  uint64_t client_stamp = 0;
  bool operator==(const EchoRequest&) const = default;
};

struct EchoResponse {
  uint64_t client_stamp = 0;  ///< echoed from the request
  uint64_t server_ticks = 0;  ///< server high-resolution clock at the reply
  bool operator==(const EchoResponse&) const = default;
};

/// Messages with no payload (requests, keep-alive, disconnect).
struct Empty {
  bool operator==(const Empty&) const = default;
};

/// A payload kept as bytes (NAT_UNRECOGNIZED_REQUEST, NAT_DISCONNECTBYTIMEOUT).
struct Opaque {
  std::vector<uint8_t> payload;
  bool operator==(const Opaque&) const = default;
};

using Body = std::variant<Empty, ConnectRequest, ServerInfo, Request, Response, ModelDefinitions,
                          FrameOfData, MessageString, EchoRequest, EchoResponse, Opaque>;

/// One NatNet message (one UDP datagram).
struct Message {
  MessageId id = MessageId::kKeepAlive;
  Body body;
  bool operator==(const Message&) const = default;
};

/// Why a datagram was rejected.
enum class DecodeErrorKind {
  kNone,
  kTooShort,        ///< fewer than the 4 header bytes
  kLengthMismatch,  ///< datagram length != 4 + nDataBytes
  kTruncated,       ///< a field would be read past the payload
  kBadCount,        ///< negative count, or more elements than bytes left
  kUnterminatedString,
  kSectionSize,     ///< 4.1+: a section's byte count disagrees with its content
  kBadEndTag,       ///< frame end-of-data tag != 0
  kTrailingBytes,   ///< payload longer than its content
  kBadPayloadSize,  ///< fixed-size message with another size
  kUnknownMessage,
  kUnknownDescription,
  kUnsupportedVersion,  ///< version 0.0 (not learnt yet) or outside 2.0-4.x
};
inline constexpr size_t kDecodeErrorKinds = 13;

/// "truncated", "bad_count", ... (stable names for counters and diagnostics).
const char* to_string(DecodeErrorKind kind);

/// Result of a decode: kind kNone on success, else what went wrong and where.
struct DecodeError {
  DecodeErrorKind kind = DecodeErrorKind::kNone;
  size_t offset = 0;   ///< byte offset in the datagram (header included)
  std::string detail;  ///< the section or field, e.g. "rigid body 2 of 3: marker ids"

  explicit operator bool() const { return kind != DecodeErrorKind::kNone; }
  /// One line: "truncated at byte 120 (rigid body 2 of 3: params)".
  std::string message() const;
};

/// Reads the 4-byte header and checks that the datagram holds exactly 4 + nDataBytes.
DecodeError decode_header(std::span<const uint8_t> datagram, MessageId& id,
                          uint16_t& payload_bytes);

/// Decodes any message. 'version' is needed only for frames and model definitions, whose
/// layout is not self-describing (take it from the server info). Never reads past 'datagram'.
DecodeError decode(std::span<const uint8_t> datagram, const Version& version, Message& out);

/// Decodes a NAT_FRAMEOFDATA datagram into 'out', reusing its storage (the client's hot path).
DecodeError decode_frame(std::span<const uint8_t> datagram, const Version& version,
                         FrameOfData& out);

/// Thrown by the encoder for data that the wire format cannot carry (a string with a NUL,
/// marker arrays of different lengths, a payload over kMaxPayloadBytes).
class EncodeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Appends nothing: replaces 'out' with the datagram of 'message' in the layout of 'version'.
/// Fields the version does not carry are not written (see normalized()).
void encode(const Message& message, const Version& version, std::vector<uint8_t>& out);
std::vector<uint8_t> encode(const Message& message, const Version& version);
/// Replaces 'out' with the NAT_FRAMEOFDATA datagram of 'frame' (the simulator's hot path).
void encode_frame(const FrameOfData& frame, const Version& version, std::vector<uint8_t>& out);

/// 'frame' with every field that 'version' does not carry reset to its default, and the
/// 2.6 float32 time stamp rounded: what decode(encode(frame)) returns.
FrameOfData normalized(FrameOfData frame, const Version& version);
ModelDefinitions normalized(ModelDefinitions defs, const Version& version);

}  // namespace airpath::mocap::natnet

#endif  // AIRPATH_MOCAP__NATNET_CORE_HPP_
