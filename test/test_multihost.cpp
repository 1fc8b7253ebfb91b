// Copyright 2026 airpath developers. Apache-2.0.
// deploy/sim_split.yaml across three machines: the laptop, robot and mocap processes each in its
// own network namespace, joined by a bridge, so DDS discovery and every topic crosses a real
// (virtual) Ethernet link. Once with multicast discovery, once with multicast disabled and
// unicast peers (deploy/cyclone_unicast.xml's recipe). Needs root and iproute2 (CI runs as root).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "system_fixture.hpp"

using airpath::cli::CommandResult;
using airpath::cli::Subprocess;
using airpath::system_tests::SystemTest;

namespace {

/// Namespaces <p>l, <p>r, <p>m (laptop, robot, mocap) with 10.232.N.1-3/24 on veth links to a
/// bridge in namespace <p>s; all deleted on destruction.
class ThreeHosts {
 public:
  static std::optional<ThreeHosts> create(std::string& reason) {
    if (geteuid() != 0) {
      reason = "not running as root (network namespaces need CAP_SYS_ADMIN)";
      return std::nullopt;
    }
    ThreeHosts h;
    const std::string p = "aph" + std::to_string(getpid() % 100000);
    const std::string net = "10.232." + std::to_string(getpid() % 250) + ".";
    h.switch_ = p + "s";
    const char* roles[] = {"l", "r", "m"};
    const std::string in_switch = "ip -n " + h.switch_ + " ";
    std::vector<std::string> steps{"ip netns add " + h.switch_,
                                   in_switch + "link add br0 type bridge",
                                   in_switch + "link set br0 type bridge mcast_snooping 0",
                                   in_switch + "link set br0 up"};
    for (int i = 0; i < 3; ++i) {
      const std::string ns = p + roles[i];
      const std::string address = net + std::to_string(i + 1);
      h.namespaces_.push_back(ns);
      h.addresses_.push_back(address);
      steps.insert(steps.end(),
                   {"ip netns add " + ns,
                    "ip link add " + ns + " netns " + ns + " type veth peer name " + ns +
                      "p netns " + h.switch_,
                    "ip -n " + h.switch_ + " link set " + ns + "p master br0",
                    "ip -n " + h.switch_ + " link set " + ns + "p up",
                    "ip -n " + ns + " addr add " + address + "/24 dev " + ns,
                    "ip -n " + ns + " link set " + ns + " up", "ip -n " + ns + " link set lo up"});
    }
    h.created_ = true;
    for (const auto& step : steps) {
      const CommandResult r = airpath::cli::run_command({"sh", "-c", step}, {}, 10.0);
      if (r.exit_code != 0) {
        reason = "'" + step + "' failed: " + r.err;
        return std::nullopt;  // the destructor removes what was made
      }
    }
    return h;
  }
  ThreeHosts(ThreeHosts&& o) noexcept
  : switch_(std::move(o.switch_)), namespaces_(std::move(o.namespaces_)),
    addresses_(std::move(o.addresses_)), created_(o.created_) {
    o.created_ = false;
  }
  ThreeHosts(const ThreeHosts&) = delete;
  ~ThreeHosts() {
    if (!created_) {
      return;
    }
    for (const auto& ns : namespaces_) {
      (void)airpath::cli::run_command({"ip", "netns", "del", ns}, {}, 10.0);
    }
    (void)airpath::cli::run_command({"ip", "netns", "del", switch_}, {}, 10.0);
  }

  /// 0 laptop, 1 robot, 2 mocap.
  const std::string& ns(int i) const { return namespaces_.at(static_cast<size_t>(i)); }
  const std::string& address(int i) const { return addresses_.at(static_cast<size_t>(i)); }

 private:
  ThreeHosts() = default;
  std::string switch_;
  std::vector<std::string> namespaces_;
  std::vector<std::string> addresses_;
  bool created_ = false;
};

std::string cyclone_xml(const ThreeHosts& h, bool unicast) {
  std::string xml =
    "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General><Interfaces>"
    "<NetworkInterface autodetermine=\"true\"/></Interfaces>";
  if (!unicast) {
    return xml + "</General></Domain></CycloneDDS>\n";
  }
  xml += "<AllowMulticast>false</AllowMulticast></General><Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20"
         "</MaxAutoParticipantIndex><Peers>";
  for (int i = 0; i < 3; ++i) {
    xml += "<Peer Address=\"" + h.address(i) + "\"/>";
  }
  return xml + "</Peers></Discovery></Domain></CycloneDDS>\n";
}

class MultiHost : public SystemTest {
 protected:
  /// Runs the three processes of sim_split.yaml in the three namespaces and checks the run.
  void run_split(bool unicast) {
    std::string reason;
    std::optional<ThreeHosts> hosts = ThreeHosts::create(reason);
    ASSERT_TRUE(hosts) << "cannot create network namespaces: " << reason;
    const std::string xml = write("cyclone.xml", cyclone_xml(*hosts, unicast));
    // sim_split.yaml as shipped, with this test's Cyclone configuration instead of loopback.
    std::ifstream in(std::string(AIRPATH_DEPLOY_DIR) + "/sim_split.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const std::string lo = "cyclone_config: cyclone_lo.xml";
    ASSERT_NE(yaml.find(lo), std::string::npos);
    yaml.replace(yaml.find(lo), lo.size(), "cyclone_config: " + xml);
    const std::string deploy = write("sim_split.yaml", yaml);
    const auto record = dir_ / "run";
    const auto in_ns = [&](int i, std::vector<std::string> args) {
      std::vector<std::string> argv{"ip", "netns", "exec", hosts->ns(i), AIRPATH_EXE, "--domain",
                                    domain()};
      argv.insert(argv.end(), args.begin(), args.end());
      return argv;
    };
    const auto start = std::chrono::steady_clock::now();
    Subprocess mocap(in_ns(2, {"run", deploy, "--process", "mocap", "--duration", "150"}));
    Subprocess robot(in_ns(1, {"run", deploy, "--process", "robot", "--duration", "150"}));
    // Discovery: the laptop's namespace sees the robot's fused pose.
    const CommandResult pose = airpath::cli::run_command(
      in_ns(0, {"topic", "echo", "robot/pose", "--count", "1", "--wait", "30"}),
      {"CYCLONEDDS_URI=file://" + xml}, 40.0);
    const double discovered_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(pose.exit_code, 0) << pose.err << robot.err() << mocap.err();
    std::printf("%s: robot/pose reached the laptop namespace %.2f s after the robot and mocap "
                "processes started\n", unicast ? "unicast peers" : "multicast", discovered_s);
    Subprocess laptop(
      in_ns(0, {"run", deploy, "--process", "laptop", "--record", record.string(), "--duration",
                "150"}));
    const CommandResult l = laptop.wait(180.0);
    robot.signal(SIGINT);
    mocap.signal(SIGINT);
    const CommandResult r = robot.wait(30.0);
    const CommandResult m = mocap.wait(30.0);
    EXPECT_EQ(l.exit_code, 0) << l.err;
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(m.exit_code, 0) << m.err;
    ASSERT_TRUE(std::filesystem::exists(record / "report.json")) << l.err;
    std::ifstream report_in(record / "report.json");
    const nlohmann::json report = nlohmann::json::parse(report_in);
    std::printf("%s: rms %.3f mm, max %.3f mm, %.1f s\n", unicast ? "unicast peers" : "multicast",
                report.at("rms_mm").get<double>(), report.at("max_mm").get<double>(),
                report.at("duration_s").get<double>());
    EXPECT_TRUE(report.at("finished").get<bool>()) << report.dump(2);
    EXPECT_LT(report.at("rms_mm").get<double>(), 1.0) << report.dump(2);
    // The robot drove: its driver received the commands across the link.
    EXPECT_NE(r.err.find("simulated Kobuki stopped after"), std::string::npos) << r.err;
  }
};

}  // namespace

TEST_F(MultiHost, sim_split_completes_a_run_across_three_namespaces_with_multicast_discovery) {
  run_split(false);
}

TEST_F(MultiHost, sim_split_completes_a_run_across_three_namespaces_with_unicast_peers) {
  run_split(true);
}
