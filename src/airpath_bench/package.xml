<?xml version="1.0"?>
<package format="3">
  <name>airpath_bench</name>
  <version>0.1.0</version>
  <description>Latency benchmarks of the airpath layer against raw Cyclone DDS: airpath_bench_hop (one-way latency of one hop between two processes) and its far-end component airpath_bench::Pong.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <depend>cyclonedds-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
