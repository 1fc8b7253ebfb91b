// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_KOBUKI__BUS_PROBE_HPP_
#define AIRPATH_KOBUKI__BUS_PROBE_HPP_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "airpath_core/endpoint.hpp"
#include "airpath_core/host.hpp"
#include "airpath_core/testing.hpp"

namespace airpath::kobuki::test {

using core::testing::test_domain;

/// A Host running on its own thread until stopped (or destroyed).
class HostThread {
 public:
  explicit HostThread(core::ProcessSpec spec) : host_(std::move(spec), core::ComponentIndex()) {
    thread_ = std::thread([this] {
      code_ = host_.run(0.0);
      done_ = true;
    });
  }
  ~HostThread() { stop(); }
  /// Stops the host and returns its exit code.
  int stop() {
    if (thread_.joinable()) {
      // stop() before run() has made its executor would be lost: repeat until it has ended.
      while (!done_) {
        host_.stop(0);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      thread_.join();
    }
    return code_;
  }

 private:
  core::Host host_;
  std::atomic<bool> done_{false};
  int code_ = -1;
  std::thread thread_;
};

/// What a test sees of the bus: the latest of everything the driver and the simulator
/// publish, and a cmd_vel writer. Callbacks run on the probe's own executor thread.
class BusProbe {
 public:
  struct State {
    bool connected = false;
    std::string fault;
    std::string firmware;
  };
  struct Pose {
    double x_m = 0, y_m = 0, yaw_rad = 0, v_m_s = 0, w_rad_s = 0;
    std::string frame;
  };

  explicit BusProbe(dds_domainid_t domain)
  : participant_(domain), exec_(participant_, clock_, 1), strand_(exec_.create_strand("probe")) {
    using namespace core;  // NOLINT
    truth_reader_ = std::make_unique<Reader<msg::Pose2D>>(
      participant_, "sim/ground_truth", qos_profile("sensor"), exec_, strand_,
      [this](const msg::Pose2D& m, const dds_sample_info_t&) {
        update([&] {
          truth_ = to_pose(m);
          ++truth_count_;
        });
      });
    pose_reader_ = std::make_unique<Reader<msg::Pose2D>>(
      participant_, "robot/pose_odom", qos_profile("sensor"), exec_, strand_,
      [this](const msg::Pose2D& m, const dds_sample_info_t&) {
        update([&] {
          odom_ = to_pose(m);
          ++odom_count_;
        });
      });
    state_reader_ = std::make_unique<Reader<msg::RobotState>>(
      participant_, "robot/state", qos_profile("state"), exec_, strand_,
      [this](const msg::RobotState& m, const dds_sample_info_t&) {
        update([&] { states_.push_back({m.connected, m.fault, m.firmware_version}); });
      });
    QosSpec diag = qos_profile("state");
    diag.depth = 10;
    diag_reader_ = std::make_unique<Reader<msg::Diagnostics>>(
      participant_, "diagnostics", diag, exec_, strand_,
      [this](const msg::Diagnostics& m, const dds_sample_info_t&) {
        update([&] {
          auto& values = diagnostics_[m.name];
          for (uint32_t i = 0; i < m.values._length; ++i) {
            values[m.values._buffer[i].key] = m.values._buffer[i].value;
          }
          ++diag_count_[m.name];
        });
      });
    cmd_writer_ = std::make_unique<Writer<msg::VelocityCommand>>(
      participant_, "control/cmd_vel", qos_profile("command"), &clock_);
    exec_.set_active(strand_, true);
    thread_ = std::thread([this] { exec_.spin(); });
  }
  ~BusProbe() {
    exec_.stop();
    thread_.join();
  }

  void command(double v, double w) {
    msg::VelocityCommand m{};
    m.header.stamp_ns = clock_.now_ns();
    m.header.frame_id = const_cast<char*>("base_link");
    m.v_m_s = v;
    m.w_rad_s = w;
    cmd_writer_->write(m);
  }

  /// Waits up to 'timeout_s' until 'pred' (called under the probe's lock) holds.
  bool wait_until(const std::function<bool()>& pred, double timeout_s) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), pred);
  }

  // Accessors for use inside wait_until predicates (the lock is held there) or via snapshot().
  const std::vector<State>& states() const { return states_; }
  const Pose& truth() const { return truth_; }
  uint64_t truth_count() const { return truth_count_; }
  const Pose& odom() const { return odom_; }
  uint64_t odom_count() const { return odom_count_; }
  uint64_t diag_count(const std::string& name) const {
    const auto it = diag_count_.find(name);
    return it == diag_count_.end() ? 0 : it->second;
  }
  /// A diagnostics value of instance 'name' as a number (NaN if absent).
  double value(const std::string& name, const std::string& key) const {
    const auto it = diagnostics_.find(name);
    if (it == diagnostics_.end()) return std::numeric_limits<double>::quiet_NaN();
    const auto v = it->second.find(key);
    return v == it->second.end() ? std::numeric_limits<double>::quiet_NaN() : std::stod(v->second);
  }
  std::string text(const std::string& name, const std::string& key) const {
    const auto it = diagnostics_.find(name);
    if (it == diagnostics_.end()) return "";
    const auto v = it->second.find(key);
    return v == it->second.end() ? "" : v->second;
  }
  /// Runs 'f' under the lock (to read several values consistently).
  template <class F>
  auto locked(F&& f) {
    std::lock_guard lock(mutex_);
    return f();
  }

 private:
  static Pose to_pose(const msg::Pose2D& m) {
    return {m.x_m, m.y_m, m.yaw_rad, m.v_m_s, m.w_rad_s, m.header.frame_id};
  }
  template <class F>
  void update(F&& f) {
    {
      std::lock_guard lock(mutex_);
      f();
    }
    cv_.notify_all();
  }

  core::Participant participant_;
  core::Clock clock_;
  core::Executor exec_;
  core::Strand& strand_;
  std::unique_ptr<core::Reader<msg::Pose2D>> truth_reader_;
  std::unique_ptr<core::Reader<msg::Pose2D>> pose_reader_;
  std::unique_ptr<core::Reader<msg::RobotState>> state_reader_;
  std::unique_ptr<core::Reader<msg::Diagnostics>> diag_reader_;
  std::unique_ptr<core::Writer<msg::VelocityCommand>> cmd_writer_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<State> states_;
  Pose truth_;
  Pose odom_;
  uint64_t truth_count_ = 0;
  uint64_t odom_count_ = 0;
  std::map<std::string, std::map<std::string, std::string>> diagnostics_;
  std::map<std::string, uint64_t> diag_count_;
  std::thread thread_;
};

}  // namespace airpath::kobuki::test

#endif  // AIRPATH_KOBUKI__BUS_PROBE_HPP_
