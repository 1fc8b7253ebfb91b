<?xml version="1.0"?>
<package format="3">
  <name>airpath_vision</name>
  <version>0.1.0</version>
  <description>Camera sources (V4L2 webcam, video file, image folder, synthetic gesture), the colour-blob detector and the gesture segmenter as components, and `airpath detect`.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <depend>libopencv-dev</depend>
  <depend>libcli11-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
