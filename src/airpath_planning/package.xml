<?xml version="1.0"?>
<package format="3">
  <name>airpath_planning</name>
  <version>0.1.0</version>
  <description>Path planning: natural cubic B-spline through the gesture (uniform, chord or centripetal knots; de Boor evaluation; arc length and its inverse), mapping from the image to the floor, a time-parametrised trajectory with a curvature- and acceleration-limited speed profile, the planner component and `airpath spline`.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <depend>libcli11-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <!-- tools/bench_spline also compares with python3-scipy when it is installed (optional). -->
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
