cmake_minimum_required(VERSION 3.22)
project(airpath_kobuki LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)  # the benchmark's numbers need an optimised build
endif()
find_package(airpath_core REQUIRED)
find_package(CLI11 REQUIRED)
set(warnings -Wall -Wextra -Wpedantic -Werror)

add_library(airpath_kobuki SHARED
  src/protocol_core.cpp src/protocol_json.cpp src/odometry_core.cpp src/driver_core.cpp
  src/sim_core.cpp src/serial_port.cpp src/kobuki_driver.cpp src/sim_kobuki.cpp)
target_include_directories(airpath_kobuki PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(airpath_kobuki PUBLIC airpath_core::airpath_core)
target_compile_options(airpath_kobuki PRIVATE ${warnings})
airpath_register_components(airpath_kobuki
  "airpath_kobuki::KobukiDriver" "airpath_kobuki::SimKobuki")

# `airpath kobuki ...` runs lib/airpath/airpath-kobuki (git-style verbs).
add_executable(airpath-kobuki src/kobuki_cli.cpp)
target_link_libraries(airpath-kobuki airpath_kobuki CLI11::CLI11)
target_compile_options(airpath-kobuki PRIVATE ${warnings})
set_target_properties(airpath-kobuki PROPERTIES INSTALL_RPATH "$ORIGIN/.."
  INSTALL_RPATH_USE_LINK_PATH TRUE)

add_executable(bench_kobuki bench/bench_kobuki.cpp)
target_link_libraries(bench_kobuki airpath_kobuki)
target_compile_options(bench_kobuki PRIVATE ${warnings})
set_target_properties(bench_kobuki PROPERTIES INSTALL_RPATH "$ORIGIN/.."
  INSTALL_RPATH_USE_LINK_PATH TRUE)

install(TARGETS airpath_kobuki EXPORT airpath_kobukiTargets LIBRARY DESTINATION lib)
# find_package(airpath_kobuki) gives airpath_kobuki::airpath_kobuki (protocol, driver core, simulated Kobuki) to other packages.
install(EXPORT airpath_kobukiTargets NAMESPACE airpath_kobuki:: DESTINATION share/${PROJECT_NAME}/cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/airpath_kobukiConfig.cmake [=[
include(CMakeFindDependencyMacro)
find_dependency(airpath_core)
include(${CMAKE_CURRENT_LIST_DIR}/airpath_kobukiTargets.cmake)
]=])
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/airpath_kobukiConfig.cmake DESTINATION share/${PROJECT_NAME}/cmake)

install(TARGETS airpath-kobuki RUNTIME DESTINATION lib/airpath)
install(TARGETS bench_kobuki RUNTIME DESTINATION lib/${PROJECT_NAME})
install(DIRECTORY include/ DESTINATION include)
install(DIRECTORY config/ DESTINATION share/${PROJECT_NAME}/config)

include(CTest)
# tools/fuzz (libFuzzer, -DAIRPATH_FUZZ=ON) and the corpus replay test (label fuzz).
airpath_add_fuzz_target(packet_finder SOURCES test/fuzz/fuzz_packet_finder.cpp
  LIBRARIES airpath_kobuki CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/seeds/packet_finder)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  set(unit_tests protocol_core packet_finder odometry_core driver_core sim_core serial_port)
  set(system_tests load_kobuki kobuki_cli driver_sim)
  foreach(unit IN LISTS unit_tests system_tests)
    add_executable(test_${unit} test/test_${unit}.cpp)
    target_link_libraries(test_${unit} airpath_kobuki GTest::gtest_main)
    target_compile_options(test_${unit} PRIVATE ${warnings})
    target_compile_definitions(test_${unit} PRIVATE
      AIRPATH_KOBUKI_CLI="$<TARGET_FILE:airpath-kobuki>")
    add_test(NAME test_${unit} COMMAND test_${unit})
    airpath_test_environment(test_${unit})
  endforeach()
  set_tests_properties(test_kobuki_cli test_driver_sim PROPERTIES LABELS system TIMEOUT 120)
  add_test(NAME bench_kobuki_smoke COMMAND bench_kobuki --quick)
  airpath_test_environment(bench_kobuki_smoke)
  set_tests_properties(bench_kobuki_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
