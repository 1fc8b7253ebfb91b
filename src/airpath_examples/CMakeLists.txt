cmake_minimum_required(VERSION 3.22)
project(airpath_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(airpath_core REQUIRED)

add_library(airpath_examples SHARED src/talker.cpp src/listener.cpp)
target_include_directories(airpath_examples PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(airpath_examples PUBLIC airpath_core::airpath_core)
target_compile_options(airpath_examples PRIVATE -Wall -Wextra -Wpedantic -Werror)
airpath_register_components(airpath_examples
  "airpath_examples::Talker" "airpath_examples::Listener")

install(TARGETS airpath_examples LIBRARY DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_executable(test_load_examples test/test_load_examples.cpp)
  target_link_libraries(test_load_examples airpath_core::airpath_core GTest::gtest_main)
  target_compile_options(test_load_examples PRIVATE -Wall -Wextra -Wpedantic -Werror)
  add_test(NAME test_load_examples COMMAND test_load_examples)
  airpath_test_environment(test_load_examples)
endif()
