cmake_minimum_required(VERSION 3.22)
project(airpath_control LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)  # the closed-loop tests and the benchmark simulate minutes
endif()
find_package(airpath_core REQUIRED)
find_package(airpath_planning REQUIRED)
find_package(airpath_kobuki REQUIRED)
find_package(airpath_mocap REQUIRED)
find_package(airpath_calibration REQUIRED)
find_package(airpath_eval REQUIRED)
find_package(CLI11 REQUIRED)
set(warnings -Wall -Wextra -Wpedantic -Werror)

# The controllers and the follower state machine (no DDS types).
add_library(airpath_control_core SHARED src/motion_core.cpp src/latency_core.cpp
  src/controller_core.cpp src/follow_core.cpp src/follower_core.cpp)
target_include_directories(airpath_control_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(airpath_control_core PUBLIC airpath_planning::airpath_planning_core
  airpath_kobuki::airpath_kobuki)
target_compile_options(airpath_control_core PRIVATE ${warnings})

# The closed loop on simulated time: follower core -> driver core -> simulated Kobuki -> mocap.
add_library(airpath_control_sim SHARED src/sim_loop.cpp src/sim_figures.cpp)
target_link_libraries(airpath_control_sim PUBLIC airpath_control_core
  airpath_mocap::airpath_mocap_core)
target_compile_options(airpath_control_sim PRIVATE ${warnings})

add_library(airpath_control SHARED src/path_follower.cpp)
target_link_libraries(airpath_control PUBLIC airpath_control_core airpath_core::airpath_core)
target_compile_options(airpath_control PRIVATE ${warnings})
airpath_register_components(airpath_control "airpath_control::PathFollower")

add_executable(bench_tracking src/bench_tracking.cpp)
target_link_libraries(bench_tracking airpath_control_sim CLI11::CLI11)
target_compile_options(bench_tracking PRIVATE ${warnings})

# Worlds unlike the follower's model: nominal vs calibrated vs online adaptation.
add_executable(bench_robustness src/bench_robustness.cpp)
target_link_libraries(bench_robustness airpath_control_sim
  airpath_calibration::airpath_calibration_sim airpath_eval::airpath_eval_core CLI11::CLI11)
target_compile_options(bench_robustness PRIVATE ${warnings})

set_target_properties(airpath_control_core airpath_control_sim airpath_control PROPERTIES
  INSTALL_RPATH "$ORIGIN" INSTALL_RPATH_USE_LINK_PATH TRUE)
set_target_properties(bench_tracking bench_robustness PROPERTIES INSTALL_RPATH "$ORIGIN/../../lib"
  INSTALL_RPATH_USE_LINK_PATH TRUE)

install(TARGETS airpath_control_core airpath_control_sim airpath_control LIBRARY DESTINATION lib)
install(TARGETS bench_tracking bench_robustness RUNTIME DESTINATION lib/${PROJECT_NAME})
install(DIRECTORY include/ DESTINATION include)
install(FILES config/airpath_control.param.yaml DESTINATION share/${PROJECT_NAME}/config)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  foreach(unit motion_core latency_core controller_core follower_core follow closed_loop
      load_path_follower)
    add_executable(test_${unit} test/test_${unit}.cpp)
    target_link_libraries(test_${unit} airpath_control_sim airpath_control GTest::gtest_main)
    target_compile_options(test_${unit} PRIVATE ${warnings})
    add_test(NAME test_${unit} COMMAND test_${unit})
  endforeach()
  airpath_test_environment(test_load_path_follower)
  target_compile_definitions(test_load_path_follower PRIVATE
    AIRPATH_CONTROL_PARAMS="${CMAKE_CURRENT_SOURCE_DIR}/config/airpath_control.param.yaml")
  add_test(NAME bench_tracking_smoke COMMAND bench_tracking --quick)
  set_tests_properties(bench_tracking_smoke PROPERTIES LABELS bench TIMEOUT 300
    PASS_REGULAR_EXPRESSION "path +controller +RMS mm +max mm")
  add_test(NAME bench_robustness_smoke COMMAND bench_robustness --quick --jobs 1)
  set_tests_properties(bench_robustness_smoke PROPERTIES LABELS bench TIMEOUT 600
    PASS_REGULAR_EXPRESSION "targets, calibrated \\+ adaptive")
endif()
