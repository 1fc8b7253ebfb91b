// Copyright 2026 airpath developers. Apache-2.0.
// libFuzzer target: any datagram, decoded as every NatNet version the codec implements, as a
// message and (NAT_FRAMEOFDATA) on the client's hot path, and fed to a client session. The
// decoders must reject what they cannot parse, never read past the datagram (ASan) or hit
// undefined behaviour (UBSan).
#include <cstdint>
#include <span>
#include <vector>

#include "airpath_mocap/client_core.hpp"
#include "airpath_mocap/natnet_core.hpp"

namespace nn = airpath::mocap::natnet;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> datagram(data, size);
  static const nn::Version kVersions[] = {{2, 0}, {2, 5}, {2, 6}, {2, 7}, {2, 9}, {3, 0},
                                          {3, 1}, {4, 0}, {4, 1}, {4, 2}};
  nn::Message message;
  nn::FrameOfData frame;
  for (const nn::Version& v : kVersions) {
    (void)nn::decode(datagram, v, message);
    (void)nn::decode_frame(datagram, v, frame);
  }
  nn::MessageId id{};
  uint16_t payload = 0;
  (void)nn::decode_header(datagram, id, payload);
  // The session with a server that answered as 4.1, then this datagram (state machine paths:
  // server info, model definitions, frames, restarts).
  static const std::vector<uint8_t> info = [] {
    nn::ServerInfo s;
    s.sender.name = "Motive";
    s.sender.natnet_version = {4, 1};
    s.has_connection_info = true;
    s.high_res_clock_frequency = 10'000'000;
    return nn::encode(nn::Message{nn::MessageId::kServerInfo, s}, {4, 1});
  }();
  airpath::mocap::ClientSession session{airpath::mocap::ClientSessionConfig{}};
  std::vector<airpath::mocap::RigidBodyPose> bodies;
  std::vector<std::vector<uint8_t>> out;
  session.on_timer(0, out);
  (void)session.handle(info, 1'000, bodies, out);
  (void)session.handle(datagram, 2'000, bodies, out);
  (void)session.handle(datagram, 3'000, bodies, out);
  session.on_timer(4'000, out);
  return 0;
}
