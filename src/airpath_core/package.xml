<?xml version="1.0"?>
<package format="3">
  <name>airpath_core</name>
  <version>0.1.0</version>
  <description>Thin C++ over the Cyclone DDS C API (RAII entities, typed readers and writers, named QoS profiles), the waitset executor, the component base class, registry and host.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_msgs</depend>
  <depend>cyclonedds-dev</depend>
  <depend>libyaml-cpp-dev</depend>
  <depend>libspdlog-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
