cmake_minimum_required(VERSION 3.22)
project(airpath_msgs LANGUAGES C CXX)

find_package(CycloneDDS REQUIRED)

file(GLOB idl_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/airpath_msgs/msg/*.idl)

# idlc's outputs are INTERFACE sources; compile them once into one shared library so every
# topic descriptor exists exactly once in a process (../shared/reference/ros2_dds.md §4).
idlc_generate(TARGET airpath_msgs_idl
  FILES ${idl_files}
  BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
  DEFAULT_EXTENSIBILITY final
  WARNINGS no-implicit-extensibility)

add_library(airpath_msgs SHARED $<TARGET_PROPERTY:airpath_msgs_idl,INTERFACE_SOURCES>)
add_dependencies(airpath_msgs airpath_msgs_idl_generate)
target_include_directories(airpath_msgs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(airpath_msgs PUBLIC CycloneDDS::ddsc)
set_target_properties(airpath_msgs PROPERTIES C_VISIBILITY_PRESET default)

install(TARGETS airpath_msgs EXPORT airpath_msgsTargets LIBRARY DESTINATION lib)
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/airpath_msgs DESTINATION include FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/airpath_msgs DESTINATION share/airpath_msgs/idl FILES_MATCHING PATTERN "*.idl")
install(EXPORT airpath_msgsTargets NAMESPACE airpath_msgs:: DESTINATION share/airpath_msgs/cmake)
include(CMakePackageConfigHelpers)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/airpath_msgsConfig.cmake
  "include(CMakeFindDependencyMacro)\nfind_dependency(CycloneDDS)\ninclude(\${CMAKE_CURRENT_LIST_DIR}/airpath_msgsTargets.cmake)\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/airpath_msgsConfig.cmake DESTINATION share/airpath_msgs/cmake)
