// Copyright 2026 airpath developers. Apache-2.0.
// DDS Security end to end: deploy/sim_split.yaml run with `airpath run --secure DIR` (folder
// from tools/make_certs) completes a run while intruders publish VelocityCommand at 50 Hz, and
// bad security files stop the host before anything starts, with one line naming the file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "system_fixture.hpp"

using airpath::cli::CommandResult;
using airpath::cli::Subprocess;
using airpath::system_tests::count_of;
using airpath::system_tests::kCommandTimeout;
using airpath::system_tests::line_with;
using airpath::system_tests::SystemTest;

namespace {

const std::string kDeploy = std::string(AIRPATH_DEPLOY_DIR) + "/sim_split.yaml";
const std::string kMakeCerts = std::string(AIRPATH_TOOLS_DIR) + "/make_certs";

/// Runs a shell command that must succeed (making and forging the test's certificates).
::testing::AssertionResult sh(const std::string& command) {
  const CommandResult r = airpath::cli::run_command({"sh", "-c", command}, {}, 120.0);
  if (r.exit_code != 0) {
    return ::testing::AssertionFailure() << command << " -> exit " << r.exit_code << ": " << r.err;
  }
  return ::testing::AssertionSuccess();
}

/// The intruder uses the deploy's own transport (loopback), as one on the robot's network would.
const std::vector<std::string> kIntruderEnv = {"CYCLONEDDS_URI=file://" +
                                               std::string(AIRPATH_DEPLOY_DIR) + "/cyclone_lo.xml"};

/// The intruder's arguments for a participant with these security files.
std::vector<std::string> intruder(const std::string& domain, const std::string& ca,
                                  const std::string& identity_dir, const std::string& perm_ca,
                                  const std::string& governance, const std::string& permissions) {
  std::vector<std::string> args = {INTRUDER_EXE, "--domain", domain, "--rate_hz", "50",
                                   "--duration_s", "25"};
  if (!identity_dir.empty()) {
    args.insert(args.end(), {"--identity_ca", ca, "--identity_certificate",
                             identity_dir + "/identity.pem", "--private_key",
                             identity_dir + "/key.pem", "--permissions_ca", perm_ca,
                             "--governance", governance, "--permissions", permissions});
  }
  return args;
}

/// The counts an intruder printed: written, matched remote readers, received commands, poses.
struct Counts {
  long written = -1;
  long matched = -1;
  long commands = -1;
  long poses = -1;
};

Counts counts_of(const std::string& out) {
  static const std::regex line(
    R"(wrote (\d+) control/cmd_vel at \S+ Hz, matched readers (\d+), received control/cmd_vel (\d+) robot/pose (\d+))");
  std::smatch m;
  Counts c;
  if (std::regex_search(out, m, line)) {
    c = {std::stol(m[1]), std::stol(m[2]), std::stol(m[3]), std::stol(m[4])};
  }
  return c;
}

}  // namespace

TEST_F(SystemTest, secured_run_completes_and_intruders_command_nothing) {
  const std::string secure = (dir_ / "secure").string();
  const std::string fake = (dir_ / "fake").string();
  ASSERT_TRUE(sh(kMakeCerts + " " + secure + " >/dev/null"));
  // The intruders' own CA, which signs whatever they like.
  ASSERT_TRUE(sh(kMakeCerts + " " + fake + " >/dev/null"));
  // Forged: permissions for the real observer identity (subscribe only) that grant it every
  // topic, signed by the fake CA; its governance lets anyone in.
  const std::string forged_xml = write("forged.xml", R"(<?xml version="1.0" encoding="UTF-8"?>
<dds><permissions><grant name="observer">
  <subject_name>CN=observer,O=airpath</subject_name>
  <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2099-01-01T00:00:00</not_after></validity>
  <allow_rule><domains><id_range><min>0</min><max>230</max></id_range></domains>
    <publish><topics><topic>*</topic></topics></publish>
    <subscribe><topics><topic>*</topic></topics></subscribe></allow_rule>
  <default>ALLOW</default></grant></permissions></dds>
)");
  const std::string forged = (dir_ / "forged.p7s").string();
  ASSERT_TRUE(sh("openssl smime -sign -text -in " + forged_xml + " -out " + forged + " -signer " +
                 fake + "/ca.pem -inkey " + fake + "/private/ca.key"));

  const auto run_dir = dir_ / "run";
  Subprocess system(airpath({"--domain", domain(), "run", "--secure", secure, kDeploy,
                             "--record", run_dir.string(), "--duration", "120"}));
  // 1. No certificate at all.
  Subprocess open(intruder(domain(), "", "", "", "", ""), kIntruderEnv);
  // 2. The real observer identity with forged permissions (and a governance of its own CA).
  Subprocess forger(intruder(domain(), secure + "/ca.pem", secure + "/observer", fake + "/ca.pem",
                             fake + "/governance.p7s", forged),
                    kIntruderEnv);
  // 3. An identity of another CA calling itself the laptop, with documents of that CA.
  Subprocess impostor(intruder(domain(), fake + "/ca.pem", fake + "/laptop", fake + "/ca.pem",
                               fake + "/governance.p7s", fake + "/laptop/permissions.p7s"),
                      kIntruderEnv);
  // The genuine observer may read every topic ...
  const CommandResult observed =
    run({"--domain", domain(), "topic", "echo", "control/cmd_vel", "--secure", secure,
         "--count", "3", "--wait", "30"});
  // ... but not write commands: its own participant refuses the writer.
  const CommandResult refused = airpath::cli::run_command(
    intruder(domain(), secure + "/ca.pem", secure + "/observer", secure + "/ca.pem",
             secure + "/governance.p7s", secure + "/observer/permissions.p7s"),
    kIntruderEnv, kCommandTimeout);

  const CommandResult r = system.wait(180.0);
  const CommandResult open_r = open.wait(60.0);
  const CommandResult forger_r = forger.wait(60.0);
  const CommandResult impostor_r = impostor.wait(60.0);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  EXPECT_EQ(observed.exit_code, 0) << observed.err;
  EXPECT_EQ(count_of(observed.out, "v_m_s:"), 3u) << observed.out;
  EXPECT_EQ(refused.exit_code, 3) << refused.out << refused.err;
  EXPECT_NE(refused.out.find("do not allow it to publish 'control/cmd_vel'"), std::string::npos)
    << refused.out;

  // Every intruder wrote at 50 Hz for 25 s, and nothing of the system reached it or matched it.
  for (const auto* i : {&open_r, &forger_r, &impostor_r}) {
    ASSERT_EQ(i->exit_code, 0) << i->out << i->err;
    const Counts c = counts_of(i->out);
    std::printf("%s\n", i->out.substr(0, i->out.find('\n')).c_str());
    EXPECT_GE(c.written, 1000) << i->out;
    EXPECT_EQ(c.matched, 0) << i->out;
    EXPECT_EQ(c.commands, 0) << i->out;
    EXPECT_EQ(c.poses, 0) << i->out;
  }

  // The driver took commands from one writer only: the laptop's follower.
  const std::string accepted = line_with(r.err, "command(s) accepted from");
  std::printf("driver: %s\n", accepted.c_str());
  EXPECT_NE(accepted.find("from 1 writer(s)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("commands from another writer"), std::string::npos) << r.err;

  std::ifstream in(run_dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  std::printf("secured run with three intruders: rms %.3f mm, max %.3f mm\n",
              report.at("rms_mm").get<double>(), report.at("max_mm").get<double>());
  EXPECT_TRUE(report.at("finished").get<bool>()) << report.dump(2);
  EXPECT_LT(report.at("rms_mm").get<double>(), 1.0) << report.dump(2);
}

TEST_F(SystemTest, without_security_the_same_intruder_drives_the_robot) {
  // The control for the test above: the open robot process takes the intruder's commands.
  Subprocess robot(airpath({"--domain", domain(), "run", kDeploy, "--process", "robot",
                            "--duration", "60"}));
  std::vector<std::string> args = intruder(domain(), "", "", "", "", "");
  args.back() = "5";  // --duration_s
  const CommandResult i = airpath::cli::run_command(args, kIntruderEnv, kCommandTimeout);
  robot.signal(SIGINT);
  const CommandResult r = robot.wait(30.0);
  ASSERT_EQ(i.exit_code, 0) << i.out << i.err;
  const Counts c = counts_of(i.out);
  EXPECT_GE(c.matched, 1) << i.out;
  EXPECT_GT(c.poses, 0) << i.out;
  const std::string accepted = line_with(r.err, "command(s) accepted from");
  std::printf("open robot: %s\n", accepted.c_str());
  ASSERT_NE(accepted.find("cmd_vel: "), std::string::npos) << r.err;
  long n = 0;
  ASSERT_EQ(std::sscanf(accepted.substr(accepted.find("cmd_vel: ")).c_str(),
                        "cmd_vel: %ld command(s) accepted from 1 writer(s)", &n), 1) << r.err;
  EXPECT_GT(n, 100) << r.err;
}

TEST_F(SystemTest, bad_security_files_stop_the_host_with_one_line_naming_the_file) {
  const std::string good = (dir_ / "good").string();
  ASSERT_TRUE(sh(kMakeCerts + " " + good + " >/dev/null"));
  struct Case {
    std::string name;
    std::string prepare;  // shell command on a copy of 'good' in $D
    std::string file;     // what the error line must name
    std::string reason;   // and say
  };
  const std::vector<Case> cases = {
    {"missing_folder", "rm -rf $D", "", "no such folder"},
    {"missing_key", "rm $D/robot/key.pem", "/robot/key.pem", "missing"},
    {"expired_identity", kMakeCerts + " --start 20200101000000Z --days 30 $D robot >/dev/null",
     "/robot/identity.pem", "certificate expired on 2020-01-31"},
    {"permissions_of_another_identity", "cp $D/laptop/permissions.p7s $D/robot/",
     "/robot/permissions.p7s", "not this identity 'CN=robot,O=airpath'"},
    {"tampered_governance", "sed -i 's/ENCRYPT/NONE/' $D/governance.p7s", "/governance.p7s",
     "signature does not verify"},
    {"identity_of_another_ca", kMakeCerts + " $D.other robot >/dev/null && cp $D.other/robot/* $D/robot/",
     "/robot/identity.pem", "not signed by the CA"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string d = (dir_ / c.name).string();
    ASSERT_TRUE(sh("cp -r " + good + " " + d + " && D=" + d + " && " + c.prepare));
    // Both ways of starting: one process, and the supervisor of all three.
    for (const bool one : {true, false}) {
      std::vector<std::string> args = {"--domain", domain(), "run", "--secure", d, kDeploy};
      if (one) {
        args.insert(args.end(), {"--process", "robot"});
      }
      const CommandResult r = run(args);
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_EQ(count_of(r.err, "\n"), 1u) << r.err;
      EXPECT_NE(r.err.find(d + c.file + ":"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(c.reason), std::string::npos) << r.err;
      EXPECT_EQ(r.err.find("started process"), std::string::npos) << r.err;
    }
  }
}
