// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_MOCAP__SIM_MOTIVE_CORE_HPP_
#define AIRPATH_MOCAP__SIM_MOTIVE_CORE_HPP_

#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "airpath_mocap/frames_core.hpp"
#include "airpath_mocap/natnet_core.hpp"
#include "airpath_mocap/udp.hpp"

namespace airpath::mocap {

/// What the simulated Motive streams and which faults it injects.
/// A second, moving rigid body for follow mode: the "leader" someone carries around the room.
/// It moves at a constant speed on a circle (counter-clockwise) or along a straight line that
/// ends after 'length_m', starting 'start_s' after the simulator starts; map frame.
struct LeaderSettings {
  bool enabled = false;
  int32_t rigid_body_id = 2;
  std::string name = "leader";
  std::string figure = "circle";  ///< circle | line
  double x_m = 1.0;               ///< circle: centre; line: start
  double y_m = 0.0;
  double yaw_rad = 0.0;           ///< line: direction of travel
  double radius_m = 1.0;          ///< circle radius
  double speed_m_s = 0.15;
  double start_s = 2.0;           ///< standing still before this
  double length_m = 3.0;          ///< line: stops after this distance
};

/// Where the leader is 't_s' seconds after the simulator's start (heading along its motion).
Pose2 leader_pose(const LeaderSettings& leader, double t_s);

struct SimMotiveSettings {
  natnet::Version version{4, 1, 0, 0};
  std::array<uint8_t, 4> app_version{3, 1, 0, 0};  ///< Motive 3.1 streams NatNet 4.1
  double rate_hz = 120.0;
  int32_t rigid_body_id = 1;
  std::string rigid_body_name = "kobuki";
  /// Marker positions in the rigid body frame (x forward, y left, z up), m.
  std::vector<Vec3> markers_m{
      {0.10, 0.0, 0.02}, {-0.06, 0.08, 0.02}, {-0.06, -0.08, 0.02}, {0.02, 0.05, 0.06}};
  double body_height_m = 0.10;       ///< rigid body origin above the floor
  AxisMap axes;                      ///< the client's motive -> map; the simulator inverts it
  double position_noise_m = 0.0002;  ///< per axis, 1 sigma
  double orientation_noise_rad = 0.0005;
  double latency_s = 0.005;            ///< mid-exposure to transmit
  /// Per frame, the delay from exposure to sending varies by a uniform +- this (reported in the
  /// camera time stamps, as Motive does); below half a frame period, so frames stay in order.
  double latency_jitter_s = 0.0;
  /// A delay after Motive's transmit stamp that the stamps do not show (network, NIC queues).
  double unreported_latency_s = 0.0;
  /// The true pose of base_link in the rigid body's frame (the pivot Motive streams is the
  /// markers' centroid, not the axle centre); PoseFusion's body_to_base_* with the same values
  /// recovers base_link. The streamed body is ground truth ⊕ body_to_base⁻¹.
  Pose2 body_to_base;
  /// Systematic error of the capture volume: positions about its origin scaled by
  /// 'volume_scale' (a wand length error) and its ground plane turned by 'volume_yaw_rad'
  /// about the vertical (the calibration square's alignment).
  double volume_scale = 1.0;
  double volume_yaw_rad = 0.0;
  double tracking_loss_rate_hz = 0.0;  ///< mean rate of tracking-loss events
  double tracking_loss_s = 0.1;        ///< length of one
  double dropout_s = 0.0;              ///< length of a dropout: no frames at all (0: none)
  double dropout_start_s = 5.0;        ///< first dropout, after the start or the first motion
  /// What dropout_start_s counts from: false, the simulator's start; true, the robot's first
  /// motion (ground truth moving), so a test's dropout comes mid-path however long start-up takes.
  bool dropout_from_motion = false;
  double dropout_every_s = 0.0;        ///< dropout period (0: only one)
  double flip_probability = 0.0;       ///< per frame: a 180 deg heading flip starts
  int flip_frames = 1;                 ///< frames one flip lasts
  int extra_static_bodies = 0;         ///< more rigid bodies (ids 100, 101, ...) standing still
  LeaderSettings leader;               ///< an optional moving body for follow mode
  uint64_t seed = 1;
  uint64_t clock_frequency_hz = 10'000'000;  ///< high-resolution clock of the camera stamps
  bool multicast = true;
  uint32_t multicast_group = 0xEFFF2A63;  ///< 239.255.42.99
  uint16_t data_port = natnet::kDataPort;
  double ground_truth_timeout_s = 0.5;  ///< no ground truth this long: the body is untracked
};

/// Recent ground-truth poses, interpolated at exposure times.
class GroundTruthTrack {
 public:
  void add(int64_t stamp_ns, const Pose2& pose, double v_m_s, double w_rad_s);
  /// The pose at 't_ns': interpolated between samples, extrapolated with the last sample's
  /// velocities for at most 'max_extrapolation_ns'; nullopt when there is no such sample.
  std::optional<Pose2> at(int64_t t_ns, int64_t max_extrapolation_ns) const;
  bool empty() const { return samples_.empty(); }

 private:
  struct Sample {
    int64_t t_ns;
    Pose2 pose;
    double v, w;
  };
  std::deque<Sample> samples_;
};

/// Counters of the simulator.
struct SimMotiveCounters {
  uint64_t frames_made = 0;
  uint64_t frames_dropped = 0;  ///< inside an injected dropout
  uint64_t flipped_frames = 0;
  uint64_t untracked_frames = 0;  ///< tracking loss or no ground truth
};

/// Builds the frames Motive would stream for a ground-truth pose, with noise and faults, and
/// the server info and model definitions that go with them. No sockets, no clock: frame k is
/// due at start + k / rate and exposed 'latency_s' (+- 'latency_jitter_s') plus
/// 'unreported_latency_s' before that; its camera stamps show all but the unreported part.
class MotiveSimulator {
 public:
  MotiveSimulator(SimMotiveSettings settings, int64_t start_ns);

  /// A ground-truth sample; the first one with the robot moving (|v| or |w| above 1 mm/s or
  /// 1 mrad/s) is the robot's first motion.
  void add_ground_truth(int64_t stamp_ns, const Pose2& pose, double v_m_s, double w_rad_s);

  /// When frame 'k' is due to be sent.
  int64_t due_ns(uint64_t k) const;
  /// Fills 'frame' for frame 'k' sent at 'transmit_ns'; false when the frame falls inside an
  /// injected dropout (then nothing is to be sent). Call with k increasing.
  bool make_frame(uint64_t k, int64_t transmit_ns, natnet::FrameOfData& frame);

  natnet::ServerInfo server_info() const;
  natnet::ModelDefinitions model_definitions() const;
  /// The server's high-resolution clock at 't_ns'.
  uint64_t ticks(int64_t t_ns) const;

  const SimMotiveSettings& settings() const { return settings_; }
  const SimMotiveCounters& counters() const { return counters_; }
  static constexpr int32_t kFirstFrameNumber = 1000;

 private:
  void add_body(natnet::FrameOfData& f, int32_t id, const Pose2& pose, bool tracked);
  /// A map point as the miscalibrated volume measures it.
  Vec3 measured(const Vec3& p_map) const;

  SimMotiveSettings settings_;
  int64_t start_ns_;
  int64_t period_ns_;
  GroundTruthTrack truth_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  int flip_left_ = 0;
  int64_t loss_until_ns_ = INT64_MIN;  // no tracking loss yet
  std::optional<int64_t> first_motion_ns_;  // the first ground truth with the robot moving
  Pose2 last_tracked_{};
  SimMotiveCounters counters_;
};

/// Motive's command port: answers connect, model definition, FrameRate and echo requests,
/// takes keep-alives silently, and remembers unicast clients (who get the frames).
class MotiveServerSession {
 public:
  struct Reply {
    std::vector<uint8_t> bytes;
    Ipv4Endpoint to;
  };
  struct Counters {
    uint64_t connects = 0;
    uint64_t model_requests = 0;
    uint64_t requests = 0;
    uint64_t keepalives = 0;
    uint64_t echoes = 0;
    uint64_t unrecognized = 0;
    uint64_t decode_errors = 0;
  };

  /// 'client_timeout_s': a unicast client silent this long gets no more frames.
  MotiveServerSession(const MotiveSimulator& sim, double client_timeout_s);

  /// Handles one datagram from 'from' that arrived at 'now_ns'; appends the replies.
  void handle(std::span<const uint8_t> datagram, const Ipv4Endpoint& from, int64_t now_ns,
              std::vector<Reply>& replies);
  /// The unicast clients still alive at 'now_ns' (expired ones are forgotten).
  const std::vector<Ipv4Endpoint>& clients(int64_t now_ns);
  /// The last frame sent, for NAT_REQUEST_FRAMEOFDATA.
  void set_last_frame(const std::vector<uint8_t>& datagram) { last_frame_ = datagram; }
  const Counters& counters() const { return counters_; }

 private:
  void touch(const Ipv4Endpoint& client, int64_t now_ns);

  const MotiveSimulator& sim_;
  int64_t client_timeout_ns_;
  std::vector<Ipv4Endpoint> clients_;
  std::vector<int64_t> last_heard_ns_;
  std::vector<uint8_t> last_frame_;
  natnet::Message message_;
  Counters counters_;
};

}  // namespace airpath::mocap

#endif  // AIRPATH_MOCAP__SIM_MOTIVE_CORE_HPP_
