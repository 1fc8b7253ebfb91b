# airpath_register_components(<shared library target> <type> [<type> ...])
#
# Adds the index file share/airpath/components/${PROJECT_NAME} with one line `type;lib/<file>`
# per type, so `airpath run` finds the library for a type name (like the ament resource index).
function(airpath_register_components target)
  get_target_property(_kind ${target} TYPE)
  if(NOT _kind STREQUAL "SHARED_LIBRARY")
    message(FATAL_ERROR "airpath_register_components: ${target} must be a SHARED library")
  endif()
  set(_index "${CMAKE_CURRENT_BINARY_DIR}/airpath_index/${PROJECT_NAME}")
  set(_content "")
  foreach(_type IN LISTS ARGN)
    string(APPEND _content "${_type};lib/$<TARGET_FILE_NAME:${target}>\n")
  endforeach()
  file(GENERATE OUTPUT "${_index}" CONTENT "${_content}")
  install(FILES "${_index}" DESTINATION share/airpath/components)
  # Found by dlopen from any prefix layout: the library's own folder holds its siblings.
  set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN")
  # The host finds the registrations through static initialisers, never through a symbol the
  # linker could see as unused.
  target_link_options(${target} PRIVATE "LINKER:--no-as-needed")
endfunction()

# airpath_test_environment(<test>...): environment for tests of a package that is not installed
# into the prefixes of its dependencies yet (colcon test runs them from the build folder).
function(airpath_test_environment)
  foreach(_test IN LISTS ARGN)
    set_property(TEST ${_test} APPEND PROPERTY ENVIRONMENT
      "AIRPATH_PREFIX_PATH=${CMAKE_INSTALL_PREFIX}"
      "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")
  endforeach()
endfunction()
