<?xml version="1.0"?>
<package format="3">
  <name>airpath_examples</name>
  <version>0.1.0</version>
  <description>Two example components (talker, listener) that show the component API and carry the placeholder demo.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
