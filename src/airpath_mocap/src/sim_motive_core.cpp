// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_mocap/sim_motive_core.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

namespace airpath::mocap {
namespace {

using natnet::MessageId;

int64_t ns(double s) {
  return static_cast<int64_t>(std::llround(s * 1e9));
}

natnet::Vec3f to_f(const Vec3& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

natnet::Quatf to_f(const Quat& q) {
  return {static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]),
          static_cast<float>(q[3])};
}

Vec3 add(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}

Vec3 scaled(const Vec3& v, double k) {
  return {k * v[0], k * v[1], k * v[2]};
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// Above 1 mm/s or 1 mrad/s the robot moves (the simulated Kobuki stands at exactly 0).
constexpr double kMovingSpeed = 1e-3;

// Marker size of a typical 14 mm passive marker.
constexpr float kMarkerSize_m = 0.014F;

}  // namespace

// ---------------------------------------------------------------------------------------------

void GroundTruthTrack::add(int64_t t, const Pose2& pose, double v, double w) {
  if (!samples_.empty() && t <= samples_.back().t_ns) {
    if (t == samples_.back().t_ns) {
      samples_.back() = {t, pose, v, w};
    }
    return;  // older than what we have: keep time order
  }
  samples_.push_back({t, pose, v, w});
  // Two seconds cover any latency the simulator is configured with.
  while (samples_.size() > 2 && samples_.front().t_ns < t - ns(2.0)) {
    samples_.pop_front();
  }
}

std::optional<Pose2> GroundTruthTrack::at(int64_t t, int64_t max_extrapolation_ns) const {
  if (samples_.empty()) {
    return std::nullopt;
  }
  if (t <= samples_.front().t_ns) {
    return samples_.front().pose;
  }
  if (t >= samples_.back().t_ns) {
    const Sample& s = samples_.back();
    const int64_t dt_ns = t - s.t_ns;
    if (dt_ns > max_extrapolation_ns) {
      return std::nullopt;
    }
    // Constant twist over dt, in the body frame.
    const double dt = 1e-9 * static_cast<double>(dt_ns);
    return compose(s.pose, Pose2{s.v * dt * std::cos(0.5 * s.w * dt),
                                 s.v * dt * std::sin(0.5 * s.w * dt), s.w * dt});
  }
  const auto hi = std::lower_bound(samples_.begin(), samples_.end(), t,
                                   [](const Sample& s, int64_t x) { return s.t_ns < x; });
  const auto lo = hi - 1;
  const double a = static_cast<double>(t - lo->t_ns) / static_cast<double>(hi->t_ns - lo->t_ns);
  return Pose2{lo->pose.x_m + a * (hi->pose.x_m - lo->pose.x_m),
               lo->pose.y_m + a * (hi->pose.y_m - lo->pose.y_m),
               wrap_angle(lo->pose.yaw_rad + a * wrap_angle(hi->pose.yaw_rad - lo->pose.yaw_rad))};
}

// ---------------------------------------------------------------------------------------------

Pose2 leader_pose(const LeaderSettings& leader, double t_s) {
  const double d = leader.speed_m_s * std::max(0.0, t_s - leader.start_s);
  if (leader.figure == "line") {
    const double travelled = std::min(d, leader.length_m);
    return Pose2{leader.x_m + travelled * std::cos(leader.yaw_rad),
                 leader.y_m + travelled * std::sin(leader.yaw_rad), wrap_angle(leader.yaw_rad)};
  }
  // Circle: starts at angle 'yaw_rad' on the circle, moves counter-clockwise.
  const double angle = leader.yaw_rad + d / leader.radius_m;
  return Pose2{leader.x_m + leader.radius_m * std::cos(angle),
               leader.y_m + leader.radius_m * std::sin(angle),
               wrap_angle(angle + 0.5 * std::numbers::pi)};
}

MotiveSimulator::MotiveSimulator(SimMotiveSettings settings, int64_t start_ns)
: settings_(std::move(settings)),
  start_ns_(start_ns),
  period_ns_(ns(1.0 / settings_.rate_hz)),
  rng_(settings_.seed) {}

void MotiveSimulator::add_ground_truth(int64_t t, const Pose2& pose, double v, double w) {
  truth_.add(t, pose, v, w);
  if (!first_motion_ns_ && (std::abs(v) > kMovingSpeed || std::abs(w) > kMovingSpeed)) {
    first_motion_ns_ = t;
  }
}

int64_t MotiveSimulator::due_ns(uint64_t k) const {
  // k / rate without accumulating the rounding of the period.
  return start_ns_ +
         static_cast<int64_t>(std::llround(static_cast<double>(k) * 1e9 / settings_.rate_hz));
}

uint64_t MotiveSimulator::ticks(int64_t t) const {
  // The server clock starts at one second of ticks when the simulator starts.
  const double s = 1.0 + 1e-9 * static_cast<double>(t - start_ns_);
  return static_cast<uint64_t>(std::max(0.0, s) *
                               static_cast<double>(settings_.clock_frequency_hz));
}

bool MotiveSimulator::make_frame(uint64_t k, int64_t transmit_ns, natnet::FrameOfData& f) {
  const SimMotiveSettings& s = settings_;
  const int64_t due = due_ns(k);
  // The dropout clock: from the start, or from the robot's first motion (none before it).
  const std::optional<int64_t> origin =
      s.dropout_from_motion ? first_motion_ns_ : std::optional<int64_t>(start_ns_);
  // Seconds into the dropout schedule (negative: before the first dropout).
  double phase = origin ? 1e-9 * static_cast<double>(due - *origin) - s.dropout_start_s : -1.0;
  if (s.dropout_s > 0.0 && phase >= 0.0) {
    if (s.dropout_every_s > 0.0) {
      phase = std::fmod(phase, s.dropout_every_s);
    }
    if (phase < s.dropout_s) {
      ++counters_.frames_dropped;
      return false;
    }
  }

  // Frames leave on the frame-rate schedule (a late tick sends them late, and the transmit
  // stamp says so); the delay from exposure to sending is latency_s plus this frame's jitter,
  // so the jitter moves the exposure, and the frames stay in order (validate: jitter below half
  // a period). Motive's own clock ends at its transmit stamp, 'unreported_latency_s' before
  // the datagram really leaves: every camera stamp is that much earlier than the truth would say.
  const double jitter_s =
      s.latency_jitter_s > 0.0 ? s.latency_jitter_s * (2.0 * uniform_(rng_) - 1.0) : 0.0;
  const double delay_s = s.latency_s + jitter_s;
  const int64_t exposure = due - ns(s.unreported_latency_s + delay_s);
  f = natnet::FrameOfData{};
  f.frame_number = kFirstFrameNumber + static_cast<int32_t>(k);
  // Motive: timestamp = frame number / frame rate exactly (natnet.md §5).
  f.timestamp_s = static_cast<double>(f.frame_number) / s.rate_hz;
  f.legacy_latency = static_cast<float>(f.timestamp_s);  // what 2.7/2.9 captures carry there
  const double software_s = std::min(0.0008, 0.2 * delay_s);
  f.camera_mid_exposure_ticks = ticks(exposure);
  f.camera_data_received_ticks = ticks(due - ns(s.unreported_latency_s + software_s));
  f.transmit_ticks = ticks(transmit_ns - ns(s.unreported_latency_s));

  std::optional<Pose2> truth = truth_.at(exposure, ns(s.ground_truth_timeout_s));
  if (truth) {
    // Motive streams the rigid body's pivot, not base_link: body = base ⊕ body_to_base⁻¹, the
    // inverse of PoseFilter::base_from_body.
    truth = compose(*truth, inverse(s.body_to_base));
  }
  bool tracked = truth.has_value();
  if (tracked) {
    if (exposure < loss_until_ns_) {
      tracked = false;
    } else if (s.tracking_loss_rate_hz > 0.0 &&
               uniform_(rng_) < s.tracking_loss_rate_hz / s.rate_hz) {
      loss_until_ns_ = exposure + ns(s.tracking_loss_s);
      tracked = false;
    }
  }
  Pose2 pose = tracked ? *truth : last_tracked_;
  if (tracked) {
    last_tracked_ = pose;
    bool flip = false;
    if (flip_left_ > 0) {
      --flip_left_;
      flip = true;
    } else if (s.flip_probability > 0.0 && uniform_(rng_) < s.flip_probability) {
      flip_left_ = std::max(1, s.flip_frames) - 1;
      flip = true;
    }
    if (flip) {
      // The fault the seed's authors fought: the solver locks onto the body turned 180 deg.
      pose.yaw_rad = wrap_angle(pose.yaw_rad + std::numbers::pi);
      ++counters_.flipped_frames;
    }
  } else {
    ++counters_.untracked_frames;
  }
  add_body(f, s.rigid_body_id, pose, tracked);
  for (int i = 0; i < s.extra_static_bodies; ++i) {
    add_body(f, 100 + i, Pose2{0.5 + 0.3 * i, -1.0, 0.0}, true);
  }
  if (s.leader.enabled) {
    add_body(f, s.leader.rigid_body_id,
             leader_pose(s.leader, 1e-9 * static_cast<double>(exposure - start_ns_)), true);
  }
  ++counters_.frames_made;
  return true;
}

void MotiveSimulator::add_body(natnet::FrameOfData& f, int32_t id, const Pose2& pose,
                               bool tracked) {
  const SimMotiveSettings& s = settings_;
  const bool main = id == s.rigid_body_id;
  // As the volume measures it: the rigid body's definition was made in the same volume, so
  // its markers are scaled too, and the ground plane's turn adds to the heading.
  Vec3 p_map = measured({pose.x_m, pose.y_m, s.body_height_m});
  Quat q_map = quat_from_yaw(pose.yaw_rad + s.volume_yaw_rad);
  if (tracked) {
    for (auto& c : p_map) {
      c += s.position_noise_m * unit_(rng_);
    }
    const double rx = s.orientation_noise_rad * unit_(rng_);
    const double ry = s.orientation_noise_rad * unit_(rng_);
    const double rz = s.orientation_noise_rad * unit_(rng_);
    q_map = normalized(multiply(q_map, Quat{0.5 * rx, 0.5 * ry, 0.5 * rz, 1.0}));
  }
  natnet::RigidBody& rb = f.rigid_bodies.emplace_back();
  rb.id = id;
  rb.position_m = to_f(s.axes.invert(p_map));
  rb.orientation_xyzw = to_f(s.axes.invert(q_map));
  rb.mean_error_m = tracked ? static_cast<float>(s.position_noise_m) : 0.0F;
  rb.params = tracked ? 0x01 : 0x00;

  std::vector<natnet::Vec3f> markers;
  for (size_t i = 0; i < s.markers_m.size(); ++i) {
    Vec3 m = add(p_map, rotate(q_map, scaled(s.markers_m[i], s.volume_scale)));
    if (tracked) {
      for (auto& c : m) {
        c += s.position_noise_m * unit_(rng_);
      }
    }
    markers.push_back(to_f(s.axes.invert(m)));
  }
  // Before 3.0 the rigid body carries its markers (ids 1..n, 14 mm).
  rb.marker_positions_m = markers;
  for (size_t i = 0; i < markers.size(); ++i) {
    rb.marker_ids.push_back(static_cast<int32_t>(i + 1));
    rb.marker_sizes_m.push_back(kMarkerSize_m);
  }
  if (!main) {
    return;
  }
  f.marker_sets.push_back({s.rigid_body_name, markers});
  f.marker_sets.push_back({"all", markers});  // Motive always adds "all" (natnet.md §4)
  if (!tracked) {
    return;  // occluded markers are not in the labeled list
  }
  for (size_t i = 0; i < markers.size(); ++i) {
    natnet::LabeledMarker& lm = f.labeled_markers.emplace_back();
    lm.id = static_cast<int32_t>((static_cast<uint32_t>(id) << 16) | static_cast<uint32_t>(i + 1));
    lm.position_m = markers[i];
    lm.size_m = kMarkerSize_m;
    lm.params = 0x04 | 0x08;  // model solved, has model
    lm.residual_m = static_cast<float>(s.position_noise_m);
  }
}

Vec3 MotiveSimulator::measured(const Vec3& p) const {
  const double c = std::cos(settings_.volume_yaw_rad), sn = std::sin(settings_.volume_yaw_rad);
  return scaled({c * p[0] - sn * p[1], sn * p[0] + c * p[1], p[2]}, settings_.volume_scale);
}

natnet::ServerInfo MotiveSimulator::server_info() const {
  natnet::ServerInfo info;
  info.sender.name = "Motive";
  info.sender.app_version = settings_.app_version;
  info.sender.natnet_version = settings_.version;
  // 3.0+ servers send the 279-byte sSender_Server (natnet.md §1).
  info.has_connection_info = settings_.version.at_least(3, 0);
  if (info.has_connection_info) {
    info.high_res_clock_frequency = settings_.clock_frequency_hz;
    info.data_port = settings_.data_port;
    info.is_multicast = settings_.multicast;
    const uint32_t g = settings_.multicast_group;
    info.multicast_group = {static_cast<uint8_t>(g >> 24), static_cast<uint8_t>(g >> 16),
                            static_cast<uint8_t>(g >> 8), static_cast<uint8_t>(g)};
  }
  return info;
}

natnet::ModelDefinitions MotiveSimulator::model_definitions() const {
  const SimMotiveSettings& s = settings_;
  natnet::ModelDefinitions d;
  std::vector<std::string> names;
  for (size_t i = 0; i < s.markers_m.size(); ++i) {
    names.push_back(s.rigid_body_name + "_" + std::to_string(i + 1));
  }
  d.marker_sets.push_back({s.rigid_body_name, names});
  d.marker_sets.push_back({"all", names});
  auto body = [&](int32_t id, const std::string& name) {
    natnet::RigidBodyDescription rb;
    rb.name = name;
    rb.id = id;
    for (size_t i = 0; i < s.markers_m.size(); ++i) {
      rb.marker_positions_m.push_back(to_f(s.axes.invert(scaled(s.markers_m[i], s.volume_scale))));
      rb.marker_required_labels.push_back(0);
      rb.marker_names.push_back("Marker" + std::to_string(i + 1));
    }
    return rb;
  };
  d.rigid_bodies.push_back(body(s.rigid_body_id, s.rigid_body_name));
  for (int i = 0; i < s.extra_static_bodies; ++i) {
    d.rigid_bodies.push_back(body(100 + i, "static_" + std::to_string(i)));
  }
  if (s.leader.enabled) {
    d.rigid_bodies.push_back(body(s.leader.rigid_body_id, s.leader.name));
  }
  return natnet::normalized(std::move(d), s.version);
}

// ---------------------------------------------------------------------------------------------

MotiveServerSession::MotiveServerSession(const MotiveSimulator& sim, double client_timeout_s)
: sim_(sim), client_timeout_ns_(ns(client_timeout_s)) {}

void MotiveServerSession::touch(const Ipv4Endpoint& client, int64_t now) {
  const auto it = std::find(clients_.begin(), clients_.end(), client);
  if (it == clients_.end()) {
    clients_.push_back(client);
    last_heard_ns_.push_back(now);
  } else {
    last_heard_ns_[static_cast<size_t>(it - clients_.begin())] = now;
  }
}

const std::vector<Ipv4Endpoint>& MotiveServerSession::clients(int64_t now) {
  for (size_t i = clients_.size(); i-- > 0;) {
    if (now - last_heard_ns_[i] > client_timeout_ns_) {
      clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(i));
      last_heard_ns_.erase(last_heard_ns_.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  return clients_;
}

void MotiveServerSession::handle(std::span<const uint8_t> datagram, const Ipv4Endpoint& from,
                                 int64_t now, std::vector<Reply>& replies) {
  const natnet::Version v = sim_.settings().version;
  if (natnet::decode(datagram, v, message_)) {
    ++counters_.decode_errors;  // Motive ignores what it cannot parse
    return;
  }
  auto reply = [&](MessageId id, natnet::Body body) {
    replies.push_back({natnet::encode(natnet::Message{id, std::move(body)}, v), from});
  };
  const bool known = std::find(clients_.begin(), clients_.end(), from) != clients_.end();
  switch (message_.id) {
    case MessageId::kConnect:
    case MessageId::kDiscovery:
      ++counters_.connects;
      touch(from, now);
      reply(MessageId::kServerInfo, sim_.server_info());
      break;
    case MessageId::kRequestModelDef:
      ++counters_.model_requests;
      reply(MessageId::kModelDef, sim_.model_definitions());
      break;
    case MessageId::kRequest: {
      ++counters_.requests;
      const std::string& cmd = std::get<natnet::Request>(message_.body).command;
      if (iequals(cmd, "FrameRate")) {
        reply(MessageId::kResponse,
              natnet::Response::from_float(static_cast<float>(sim_.settings().rate_hz)));
      } else {
        ++counters_.unrecognized;
        reply(MessageId::kUnrecognizedRequest, natnet::Opaque{});
      }
      break;
    }
    case MessageId::kKeepAlive:
      ++counters_.keepalives;
      if (known) {
        touch(from, now);
      }
      break;
    case MessageId::kEchoRequest:
      ++counters_.echoes;
      if (known) {
        touch(from, now);
      }
      reply(MessageId::kEchoResponse,
            natnet::EchoResponse{std::get<natnet::EchoRequest>(message_.body).client_stamp,
                                 sim_.ticks(now)});
      break;
    case MessageId::kRequestFrameOfData:
      if (!last_frame_.empty()) {
        replies.push_back({last_frame_, from});
      }
      break;
    case MessageId::kDisconnect:
      if (known) {
        const auto it = std::find(clients_.begin(), clients_.end(), from);
        last_heard_ns_.erase(last_heard_ns_.begin() + (it - clients_.begin()));
        clients_.erase(it);
      }
      break;
    default:
      ++counters_.unrecognized;
      reply(MessageId::kUnrecognizedRequest, natnet::Opaque{});
      break;
  }
}

}  // namespace airpath::mocap
