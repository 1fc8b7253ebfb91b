<?xml version="1.0"?>
<package format="3">
  <name>airpath_system_tests</name>
  <version>0.1.0</version>
  <description>System tests across packages: `airpath run` of multi-process deploys over DDS on loopback, the supervisor, and `airpath topic list/echo/hz` against running components.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <test_depend>airpath_cli</test_depend>
  <test_depend>airpath_core</test_depend>
  <test_depend>airpath_examples</test_depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
