<?xml version="1.0"?>
<package format="3">
  <name>airpath_eval</name>
  <version>0.1.0</version>
  <description>Run evaluation: RMS and maximum deviation of the driven path from the planned curve, duration, lengths and controller settings; the evaluator component that writes a run folder (planned.csv, actual.csv, report.json, plot.png) for every finished run, and `airpath eval` for the same report offline.</description>
  <maintainer email="dev@airpath.invalid">airpath developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>airpath_core</depend>
  <depend>airpath_msgs</depend>
  <depend>airpath_planning</depend>
  <depend>libopencv-dev</depend>
  <depend>nlohmann-json3-dev</depend>
  <depend>libcli11-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
