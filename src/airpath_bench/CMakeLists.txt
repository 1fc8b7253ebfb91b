cmake_minimum_required(VERSION 3.22)
project(airpath_bench LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  # An unoptimised benchmark measures the compiler, not the transport.
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
find_package(CycloneDDS REQUIRED)
find_package(airpath_core REQUIRED)
set(strict_warnings -Wall -Wextra -Wpedantic -Werror)

# The far-end component, loaded by name by the ponger's Host.
add_library(airpath_bench SHARED src/pong.cpp)
target_link_libraries(airpath_bench PRIVATE airpath_core::airpath_core)
target_compile_options(airpath_bench PRIVATE ${strict_warnings})
airpath_register_components(airpath_bench "airpath_bench::Pong")

add_executable(airpath_bench_hop src/bench_hop.cpp src/child_process.cpp src/ours_hop.cpp
  src/raw_hop.cpp src/stats.cpp)
target_link_libraries(airpath_bench_hop PRIVATE airpath_core::airpath_core CycloneDDS::ddsc)
target_compile_options(airpath_bench_hop PRIVATE ${strict_warnings})
set_target_properties(airpath_bench_hop PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")

install(TARGETS airpath_bench LIBRARY DESTINATION lib)
install(TARGETS airpath_bench_hop RUNTIME DESTINATION bin)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_executable(test_stats test/test_stats.cpp src/stats.cpp)
  target_include_directories(test_stats PRIVATE src)
  target_link_libraries(test_stats GTest::gtest_main)
  add_executable(test_load_pong test/test_load_pong.cpp)
  target_link_libraries(test_load_pong airpath_core::airpath_core GTest::gtest_main)
  foreach(test test_stats test_load_pong)
    target_compile_options(${test} PRIVATE ${strict_warnings})
    add_test(NAME ${test} COMMAND ${test})
  endforeach()
  # Smoke run of the benchmark: it must finish and print both cases; no timing is asserted.
  add_test(NAME bench_hop_quick COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:airpath_bench_hop>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/test/bench_hop_quick.cmake)
  set_tests_properties(bench_hop_quick PROPERTIES LABELS bench TIMEOUT 120)
  airpath_test_environment(test_load_pong bench_hop_quick)
endif()
