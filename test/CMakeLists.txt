cmake_minimum_required(VERSION 3.22)
project(airpath_system_tests LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

include(CTest)
if(BUILD_TESTING)
  find_package(airpath_core REQUIRED)
  find_package(airpath_cli REQUIRED)
  find_package(GTest REQUIRED)
  # Each test drives the installed `airpath` as a user would, on its own DDS domain.
  foreach(name run_deploy topic_tools)
    add_executable(test_${name} test_${name}.cpp)
    target_link_libraries(test_${name} airpath_cli::airpath_cli GTest::gtest_main)
    target_compile_options(test_${name} PRIVATE -Wall -Wextra -Wpedantic -Werror)
    target_compile_definitions(test_${name} PRIVATE
      AIRPATH_EXE="$<TARGET_FILE:airpath_cli::airpath>"
      AIRPATH_DEPLOY_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../deploy")
    add_test(NAME test_${name} COMMAND test_${name})
    set_tests_properties(test_${name} PROPERTIES LABELS system TIMEOUT 300)
    airpath_test_environment(test_${name})
  endforeach()
endif()
