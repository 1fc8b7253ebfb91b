// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "airpath_cli/deploy.hpp"

namespace fs = std::filesystem;
using airpath::cli::check_cyclone_peers;
using airpath::cli::Deploy;
using airpath::cli::DeployError;
using airpath::cli::ParamOverride;
using airpath::cli::parse_deploy;

namespace {

constexpr const char* kFull = R"(domain_id: 42
clock_rate: 2.5
processes:
  demo:
    host: robot
    threads: 3
    components:
      talker:
        type: airpath_examples::Talker
        params: {period_s: 0.1}
        remap: {chatter: demo/chatter}
        qos: {chatter: {depth: 5}}
  other:
    components:
      listener:
        type: airpath_examples::Listener
)";

/// The error parse_deploy throws for 'text' (as file "d.yaml").
DeployError error_of(const std::string& text, const std::vector<ParamOverride>& sets = {}) {
  try {
    (void)parse_deploy(text, "d.yaml", sets);
  } catch (const DeployError& e) {
    return e;
  }
  ADD_FAILURE() << "no DeployError for:\n" << text;
  return DeployError("", 0, "");
}

}  // namespace

TEST(Deploy, reads_every_setting) {
  const Deploy d = parse_deploy(kFull, "d.yaml");
  EXPECT_EQ(d.domain_id, 42u);
  EXPECT_DOUBLE_EQ(d.clock_rate, 2.5);
  EXPECT_TRUE(d.cyclone_config.empty());
  EXPECT_EQ(d.processes_line, 3);
  ASSERT_EQ(d.processes.size(), 2u);
  const auto& demo = d.processes[0];
  EXPECT_EQ(demo.spec.name, "demo");
  EXPECT_EQ(demo.host, "robot");
  EXPECT_EQ(demo.line, 4);
  EXPECT_EQ(demo.spec.threads, 3u);
  EXPECT_EQ(demo.spec.domain_id, 42u);
  EXPECT_DOUBLE_EQ(demo.spec.clock_rate, 2.5);
  ASSERT_EQ(demo.spec.instances.size(), 1u);
  const auto& talker = demo.spec.instances[0];
  EXPECT_EQ(talker.name, "talker");
  EXPECT_EQ(talker.type, "airpath_examples::Talker");
  EXPECT_EQ(talker.line, 8);
  EXPECT_DOUBLE_EQ(talker.params["period_s"].as<double>(), 0.1);
  EXPECT_EQ(talker.remap.at("chatter"), "demo/chatter");
  EXPECT_EQ(talker.qos.at("chatter")["depth"].as<int>(), 5);
  EXPECT_EQ(d.find("other")->spec.instances[0].name, "listener");
  EXPECT_EQ(d.find("nope"), nullptr);
  EXPECT_EQ(d.process_names(), "demo, other");
  EXPECT_EQ(d.specs().size(), 2u);
}

TEST(Deploy, defaults_when_settings_are_absent) {
  const Deploy d = parse_deploy("processes: {p: {components: {t: {type: T}}}}", "d.yaml");
  EXPECT_EQ(d.domain_id, DDS_DOMAIN_DEFAULT);
  EXPECT_DOUBLE_EQ(d.clock_rate, 1.0);
  EXPECT_EQ(d.processes[0].spec.threads, 1u);
  EXPECT_TRUE(d.processes[0].host.empty());
  EXPECT_FALSE(d.processes[0].spec.instances[0].params.IsMap());
}

TEST(Deploy, error_text_is_file_line_message) {
  const DeployError e = error_of("processes:\n  p:\n    thread: 2\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(std::string(e.what()),
            "d.yaml:3: unknown key 'thread' in process 'p' (expected: host, threads, components)");
}

TEST(Deploy, rejects_unknown_keys_at_every_level) {
  EXPECT_EQ(error_of("domain: 1\nprocesses: {}\n").line(), 1);
  EXPECT_EQ(error_of("processes:\n  p:\n    components:\n      t:\n        typ: T\n").line(), 5);
  EXPECT_NE(std::string(error_of("procs: {}\n").what()).find("expected: domain_id, "),
            std::string::npos);
}

TEST(Deploy, rejects_wrong_types) {
  const DeployError threads = error_of(
    "processes:\n  p:\n    threads: many\n    components: {t: {type: T}}\n");
  EXPECT_EQ(threads.line(), 3);
  EXPECT_EQ(threads.message(),
            "'processes.p.threads' must be a non-negative integer, got 'many'");
  EXPECT_EQ(error_of("processes: [a, b]\n").line(), 1);
  EXPECT_EQ(error_of("domain_id: 999\nprocesses: {p: {components: {t: {type: T}}}}\n").line(), 1);
  EXPECT_EQ(error_of("clock_rate: 0\nprocesses: {p: {components: {t: {type: T}}}}\n").line(), 1);
  EXPECT_EQ(error_of("processes:\n  p:\n    threads: 0\n    components: {t: {type: T}}\n")
              .line(), 3);
  EXPECT_EQ(error_of("processes:\n  p:\n    components:\n      t: {type: T, params: 5}\n")
              .line(), 4);
}

TEST(Deploy, rejects_missing_sections) {
  EXPECT_NE(error_of("").message().find("empty"), std::string::npos);
  EXPECT_NE(error_of("domain_id: 1\n").message().find("no 'processes'"), std::string::npos);
  EXPECT_NE(error_of("processes:\n  p:\n    threads: 1\n").message().find("no 'components'"),
            std::string::npos);
  const DeployError type = error_of("processes:\n  p:\n    components:\n      t: {}\n");
  EXPECT_EQ(type.line(), 4);
  EXPECT_NE(type.message().find("instance 't' has no 'type'"), std::string::npos);
}

TEST(Deploy, rejects_duplicate_instance_in_one_process) {
  const DeployError e = error_of(
    "processes:\n  p:\n    components:\n      t: {type: A}\n      t: {type: B}\n");
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(e.message().find("duplicate instance name 't'"), std::string::npos);
  EXPECT_NE(e.message().find("first at line 4"), std::string::npos);
}

TEST(Deploy, rejects_duplicate_instance_across_processes) {
  const DeployError e = error_of(
    "processes:\n  p:\n    components: {t: {type: A}}\n  q:\n    components:\n"
    "      t: {type: B}\n");
  EXPECT_EQ(e.line(), 6);
  EXPECT_NE(e.message().find("already in process 'p' at line 3"), std::string::npos);
}

TEST(Deploy, rejects_duplicate_keys_anywhere) {
  EXPECT_EQ(error_of("processes:\n  p: {components: {t: {type: A}}}\n  p: {}\n").line(), 3);
  EXPECT_EQ(error_of("processes:\n  p:\n    components:\n      t:\n        type: A\n"
                     "        params:\n          x: 1\n          x: 2\n").line(), 8);
}

TEST(Deploy, rejects_bad_qos_overrides) {
  const DeployError e = error_of(
    "processes:\n  p:\n    components:\n      t:\n        type: A\n"
    "        qos: {chatter: {dept: 5}}\n");
  EXPECT_EQ(e.line(), 6);
  EXPECT_NE(e.message().find("unknown qos key 'dept'"), std::string::npos);
  EXPECT_NE(error_of("processes:\n  p:\n    components:\n      t:\n        type: A\n"
                     "        qos: {chatter: {reliability: maybe}}\n").message().find("maybe"),
            std::string::npos);
}

TEST(Deploy, resolves_cyclone_config_next_to_the_deploy_file) {
  const fs::path dir = fs::temp_directory_path() / ("airpath_deploy_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "lo.xml") << "<CycloneDDS/>\n";
  const std::string text = "cyclone_config: lo.xml\nprocesses: {p: {components: {t: {type: T}}}}\n";
  const Deploy d = parse_deploy(text, (dir / "d.yaml").string());
  EXPECT_EQ(d.cyclone_config, (dir / "lo.xml").string());
  const DeployError e = error_of("cyclone_config: nowhere.xml\nprocesses: {}\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_NE(e.message().find("cyclone_config 'nowhere.xml' not found"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Deploy, set_overrides_a_parameter_of_any_process) {
  const Deploy d = parse_deploy(kFull, "d.yaml",
                                {ParamOverride::parse("talker.period_s=0.5"),
                                 ParamOverride::parse("listener.expected_count=3")});
  EXPECT_DOUBLE_EQ(d.processes[0].spec.instances[0].params["period_s"].as<double>(), 0.5);
  EXPECT_EQ(d.processes[1].spec.instances[0].params["expected_count"].as<int>(), 3);
  // A value from the command line has no position in the file.
  EXPECT_EQ(d.processes[0].spec.instances[0].params["period_s"].Mark().line, -1);
}

TEST(Deploy, set_naming_an_unknown_instance_is_an_error) {
  const DeployError e = error_of(kFull, {ParamOverride::parse("talkr.period_s=1")});
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.message().find("names no instance of this deploy (instances: talker, listener)"),
            std::string::npos);
}

TEST(ParamOverride, splits_at_the_last_dot_before_the_equals_sign) {
  const auto set = ParamOverride::parse("my.talker.text=a.b=c");
  EXPECT_EQ(set.instance, "my.talker");
  EXPECT_EQ(set.param, "text");
  EXPECT_EQ(set.value, "a.b=c");
  EXPECT_THROW(ParamOverride::parse("talker=1"), std::invalid_argument);
  EXPECT_THROW(ParamOverride::parse("talker.period_s"), std::invalid_argument);
  EXPECT_THROW(ParamOverride::parse(".x=1"), std::invalid_argument);
  EXPECT_THROW(ParamOverride::parse("t.=1"), std::invalid_argument);
}

TEST(Deploy, runs_on_matches_host_names) {
  using airpath::cli::runs_on;
  EXPECT_TRUE(runs_on("", "laptop"));
  EXPECT_TRUE(runs_on("localhost", "laptop"));
  EXPECT_TRUE(runs_on("laptop", "laptop"));
  EXPECT_TRUE(runs_on("laptop", "laptop.lab.example"));
  EXPECT_FALSE(runs_on("robot", "laptop"));
  EXPECT_FALSE(runs_on("lap", "laptop"));
  const Deploy d = parse_deploy(kFull, "d.yaml");
  const auto local = airpath::cli::local_processes(d, "laptop");
  ASSERT_EQ(local.size(), 1u);
  EXPECT_EQ(local[0]->spec.name, "other");
}

TEST(Deploy, check_components_reports_unknown_types_and_bad_params_at_the_instance) {
  const airpath::core::ComponentIndex index;
  const Deploy bad_type = parse_deploy(
    "processes:\n  p:\n    components:\n      t:\n        type: airpath_examples::Talkr\n",
    "d.yaml");
  try {
    airpath::cli::check_components(bad_type, bad_type.processes[0], index);
    ADD_FAILURE() << "unknown type accepted";
  } catch (const DeployError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(e.message().find("unknown component type 'airpath_examples::Talkr'"),
              std::string::npos);
    EXPECT_NE(e.message().find("airpath_examples::Talker"), std::string::npos);
  }
  const Deploy bad_param = parse_deploy(
    "processes:\n  p:\n    components:\n      t:\n        type: airpath_examples::Talker\n"
    "        params:\n          period: 1\n", "d.yaml");
  try {
    airpath::cli::check_components(bad_param, bad_param.processes[0], index);
    ADD_FAILURE() << "unknown parameter accepted";
  } catch (const DeployError& e) {
    EXPECT_EQ(e.line(), 7) << e.what();
    EXPECT_NE(e.message().find("unknown parameter 'period'"), std::string::npos);
  }
}

TEST(CyclonePeers, a_peer_without_an_address_is_refused_at_its_line_unless_for_another_domain) {
  const auto dir = std::filesystem::temp_directory_path() / ("airpath_peers_" +
                                                             std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string xml = (dir / "peers.xml").string();
  std::ofstream(xml) << "<CycloneDDS>\n"
                        "  <Domain Id=\"5\">\n"
                        "    <Discovery><Peers>\n"
                        "      <Peer address=\"127.0.0.1:7410\"/>\n"
                        "      <Peer/>\n"
                        "    </Peers></Discovery>\n"
                        "  </Domain>\n"
                        "</CycloneDDS>\n";
  EXPECT_NO_THROW(check_cyclone_peers(xml, 6));
  try {
    check_cyclone_peers(xml, 5);
    ADD_FAILURE() << "no error";
  } catch (const DeployError& e) {
    EXPECT_EQ(e.file(), xml);
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(e.message().find("<Peer> without an Address"), std::string::npos) << e.what();
  }
  // Not checkable here, and not machines: passed on to Cyclone.
  std::ofstream(xml) << "<CycloneDDS><Domain><Discovery><Peers>\n"
                        "  <Peer Address=\"${ROBOT_IP}\"/>\n"
                        "  <Peer Address=\"239.255.0.1\"/>\n"
                        "</Peers></Discovery></Domain></CycloneDDS>\n";
  EXPECT_NO_THROW(check_cyclone_peers(xml, 0));
  std::ofstream(xml) << "<CycloneDDS>\n  <Domain>\n</CycloneDDS>\n";
  try {
    check_cyclone_peers(xml, 0);
    ADD_FAILURE() << "no error";
  } catch (const DeployError& e) {
    EXPECT_NE(e.message().find("not well-formed XML"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}
