cmake_minimum_required(VERSION 3.22)
project(airpath_msgs LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include(CTest)
find_package(CycloneDDS REQUIRED)

file(GLOB idl_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/airpath_msgs/msg/*.idl)
set(idlc_args
  FILES ${idl_files}
  BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
  DEFAULT_EXTENSIBILITY final
  WARNINGS no-implicit-extensibility)
set(strict_warnings -Wall -Wextra -Wpedantic -Werror)

# idlc backend writing airpath_msgs/msg/<File>.hpp; built first, then loaded by `idlc -l <path>`.
add_library(airpath_idlc_cxx MODULE plugin/idlc_cxx_generator.c)
set_target_properties(airpath_idlc_cxx PROPERTIES C_STANDARD 11 C_VISIBILITY_PRESET hidden)
target_link_libraries(airpath_idlc_cxx PRIVATE CycloneDDS::idl)
target_compile_options(airpath_idlc_cxx PRIVATE ${strict_warnings})
if(CMAKE_C_FLAGS MATCHES "-fsanitize")
  # tools/fuzz and tools/test --sanitize instrument everything through CMAKE_C_FLAGS; idlc
  # (not instrumented) loads this plugin, which must not need the sanitizer runtimes.
  target_compile_options(airpath_idlc_cxx PRIVATE -fno-sanitize=all)
  target_link_options(airpath_idlc_cxx PRIVATE -fno-sanitize=all)
endif()

# idlc's outputs are INTERFACE sources; compile them once into one shared library so every
# topic descriptor exists exactly once in a process (../shared/reference/ros2_dds.md §4).
idlc_generate(TARGET airpath_msgs_idl ${idlc_args})
idlc_generate_generic(TARGET airpath_msgs_cxx ${idlc_args}
  BACKEND $<TARGET_FILE:airpath_idlc_cxx>
  SUFFIXES .hpp
  DEPENDS airpath_idlc_cxx)

# Umbrella headers that only list the per-file headers.
set(idl_stems "")
foreach(idl IN LISTS idl_files)
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND idl_stems ${stem})
endforeach()
set(umbrella_headers ${CMAKE_CURRENT_BINARY_DIR}/airpath_msgs/msgs.hpp
                     ${CMAKE_CURRENT_BINARY_DIR}/airpath_msgs/type_list.hpp)
add_custom_command(OUTPUT ${umbrella_headers}
  COMMAND ${CMAKE_COMMAND} "-DSTEMS=${idl_stems}" -DOUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_msgs_hpp.cmake
  DEPENDS ${idl_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_msgs_hpp.cmake
  COMMENT "Generating airpath_msgs/msgs.hpp and type_list.hpp"
  VERBATIM)
add_custom_target(airpath_msgs_umbrella DEPENDS ${umbrella_headers})

add_library(airpath_msgs SHARED $<TARGET_PROPERTY:airpath_msgs_idl,INTERFACE_SOURCES>
  src/reflection.cpp)
add_dependencies(airpath_msgs airpath_msgs_idl_generate airpath_msgs_cxx_generate
  airpath_msgs_umbrella)
target_include_directories(airpath_msgs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(airpath_msgs PUBLIC CycloneDDS::ddsc)
target_compile_features(airpath_msgs PUBLIC cxx_std_20)
target_compile_options(airpath_msgs PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${strict_warnings}>)
set_target_properties(airpath_msgs PROPERTIES C_VISIBILITY_PRESET default)

install(TARGETS airpath_msgs EXPORT airpath_msgsTargets LIBRARY DESTINATION lib)
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/airpath_msgs DESTINATION include
  FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/airpath_msgs DESTINATION include)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/airpath_msgs DESTINATION share/airpath_msgs/idl
  FILES_MATCHING PATTERN "*.idl")
install(EXPORT airpath_msgsTargets NAMESPACE airpath_msgs:: DESTINATION share/airpath_msgs/cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/airpath_msgsConfig.cmake
  "include(CMakeFindDependencyMacro)\nfind_dependency(CycloneDDS)\n"
  "include(\${CMAKE_CURRENT_LIST_DIR}/airpath_msgsTargets.cmake)\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/airpath_msgsConfig.cmake
  DESTINATION share/airpath_msgs/cmake)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
