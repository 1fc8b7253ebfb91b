cmake_minimum_required(VERSION 3.22)
project(airpath_core LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(CycloneDDS REQUIRED)
find_package(airpath_msgs REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

add_library(airpath_core SHARED
  src/clock.cpp src/component.cpp src/component_index.cpp src/endpoint.cpp src/entity.cpp
  src/executor.cpp src/host.cpp src/log.cpp src/qos.cpp)
target_include_directories(airpath_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(airpath_core PUBLIC airpath_msgs::airpath_msgs CycloneDDS::ddsc yaml-cpp
  spdlog::spdlog Threads::Threads ${CMAKE_DL_LIBS})
target_compile_options(airpath_core PRIVATE -Wall -Wextra -Wpedantic -Werror)

install(TARGETS airpath_core EXPORT airpath_coreTargets LIBRARY DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
install(EXPORT airpath_coreTargets NAMESPACE airpath_core:: DESTINATION share/airpath_core/cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/airpath_coreConfig.cmake [=[
include(CMakeFindDependencyMacro)
find_dependency(CycloneDDS)
find_dependency(airpath_msgs)
find_dependency(yaml-cpp)
find_dependency(spdlog)
find_dependency(Threads)
include(${CMAKE_CURRENT_LIST_DIR}/airpath_coreTargets.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/airpath_core-extras.cmake)
]=])
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/airpath_coreConfig.cmake cmake/airpath_core-extras.cmake
  cmake/fuzz_replay_main.cpp DESTINATION share/airpath_core/cmake)

include(CTest)
if(BUILD_TESTING)
  include(cmake/airpath_core-extras.cmake)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(unit qos params clock executor endpoint roundtrip entity)
    add_executable(test_${unit} test/test_${unit}.cpp)
    target_link_libraries(test_${unit} airpath_core GTest::gtest_main)
    target_compile_options(test_${unit} PRIVATE -Wall -Wextra -Wpedantic -Werror)
    add_test(NAME test_${unit} COMMAND test_${unit})
    airpath_test_environment(test_${unit})
  endforeach()
endif()
