<?xml version="1.0"?>
<package format="3">
  <name>airpath_kobuki</name>
  <version>0.1.0</version>
  <description>Kobuki base: serial protocol codec, odometry, the driver component, a simulated Kobuki that speaks the real protocol on a pty, and the `airpath kobuki` verb.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <depend>libcli11-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
