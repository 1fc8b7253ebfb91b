<?xml version="1.0"?>
<package format="3">
  <name>airpath_cli</name>
  <version>0.1.0</version>
  <description>The airpath command: strict deploy-file loader, `run` (one process or a supervisor of every process of this machine), `components`, `topic list/echo/hz`, and git-style external verbs (airpath-X).</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <depend>libyaml-cpp-dev</depend>
  <depend>libtinyxml2-dev</depend>
  <depend>libssl-dev</depend>
  <exec_depend>openssl</exec_depend>
  <build_depend>libcli11-dev</build_depend>
  <test_depend>libgtest-dev</test_depend>
  <test_depend>airpath_examples</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
