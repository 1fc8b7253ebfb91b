find_package(GTest REQUIRED)
include(GoogleTest)

# Loopback only, so parallel test runs on one machine stay off the real network.
set(loopback_uri
  "CYCLONEDDS_URI=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>")

foreach(unit reflection roundtrip)
  add_executable(test_${unit} test_${unit}.cpp)
  target_link_libraries(test_${unit} PRIVATE airpath_msgs GTest::gtest_main)
  target_compile_options(test_${unit} PRIVATE ${strict_warnings})
  gtest_discover_tests(test_${unit} PROPERTIES ENVIRONMENT "${loopback_uri}" TIMEOUT 60)
endforeach()
