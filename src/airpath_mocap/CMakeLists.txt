cmake_minimum_required(VERSION 3.22)
project(airpath_mocap LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)  # the decoder and the 360 Hz path are benchmarked
endif()
find_package(airpath_core REQUIRED)
find_package(CLI11 REQUIRED)
set(warnings -Wall -Wextra -Wpedantic -Werror)

# DDS-free core: NatNet codec, frames, client session, simulator, pose fusion, UDP.
add_library(airpath_mocap_core SHARED src/natnet_core.cpp src/frames_core.cpp src/udp.cpp
  src/client_core.cpp src/sim_motive_core.cpp src/pose_fusion_core.cpp)
target_include_directories(airpath_mocap_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_options(airpath_mocap_core PRIVATE ${warnings})

# The components, loaded by the host by name.
add_library(airpath_mocap SHARED src/natnet_client.cpp src/sim_motive.cpp src/pose_fusion.cpp
  src/odometry_pose.cpp src/diagnostics.cpp src/pose_common.cpp)
target_link_libraries(airpath_mocap PUBLIC airpath_mocap_core airpath_core::airpath_core)
target_compile_options(airpath_mocap PRIVATE ${warnings})
airpath_register_components(airpath_mocap "airpath_mocap::NatnetClient" "airpath_mocap::SimMotive"
  "airpath_mocap::PoseFusion" "airpath_mocap::OdometryPose")

# `airpath mocap ...` (the airpath CLI runs lib/airpath/airpath-<verb>).
add_executable(airpath-mocap cli/airpath_mocap.cpp)
target_link_libraries(airpath-mocap airpath_mocap_core CLI11::CLI11)
target_compile_options(airpath-mocap PRIVATE ${warnings})
add_executable(bench_mocap cli/bench_mocap.cpp)
target_link_libraries(bench_mocap airpath_mocap)
target_compile_options(bench_mocap PRIVATE ${warnings})

set_target_properties(airpath_mocap PROPERTIES INSTALL_RPATH "$ORIGIN")
set_target_properties(airpath-mocap bench_mocap PROPERTIES INSTALL_RPATH "$ORIGIN/..")
install(TARGETS airpath_mocap_core EXPORT airpath_mocapTargets LIBRARY DESTINATION lib)
install(TARGETS airpath_mocap LIBRARY DESTINATION lib)
# find_package(airpath_mocap) gives airpath_mocap::airpath_mocap_core (NatNet codec, simulator core, pose filter) to other packages.
install(EXPORT airpath_mocapTargets NAMESPACE airpath_mocap:: DESTINATION share/${PROJECT_NAME}/cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/airpath_mocapConfig.cmake [=[
include(CMakeFindDependencyMacro)
include(${CMAKE_CURRENT_LIST_DIR}/airpath_mocapTargets.cmake)
]=])
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/airpath_mocapConfig.cmake DESTINATION share/${PROJECT_NAME}/cmake)

install(TARGETS airpath-mocap RUNTIME DESTINATION lib/airpath)
install(TARGETS bench_mocap RUNTIME DESTINATION lib/airpath_mocap)
install(DIRECTORY include/ DESTINATION include)

include(CTest)
# tools/fuzz (libFuzzer, -DAIRPATH_FUZZ=ON) and the corpus replay test (label fuzz).
airpath_add_fuzz_target(natnet SOURCES test/fuzz/fuzz_natnet.cpp LIBRARIES airpath_mocap_core
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/test/fixtures/natnet)
if(BUILD_TESTING)
  add_subdirectory(test)
endif()
