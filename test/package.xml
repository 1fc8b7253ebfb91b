<?xml version="1.0"?>
<package format="3">
  <name>airpath_system_tests</name>
  <version>0.1.0</version>
  <description>System tests across packages: `airpath run` of multi-process deploys over DDS on loopback, the supervisor, `airpath topic list/echo/hz`, the simulated end-to-end runs of deploy/sim.yaml and sim_split.yaml; and bench_chain (mocap to Kobuki command latency).</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_kobuki</depend>
  <depend>airpath_mocap</depend>
  <depend>airpath_planning</depend>
  <depend>libcli11-dev</depend>
  <test_depend>airpath_cli</test_depend>
  <test_depend>airpath_examples</test_depend>
  <test_depend>airpath_vision</test_depend>
  <test_depend>airpath_control</test_depend>
  <test_depend>airpath_eval</test_depend>
  <test_depend>airpath_calibration</test_depend>
  <test_depend>nlohmann-json3-dev</test_depend>
  <test_depend>libyaml-cpp-dev</test_depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
