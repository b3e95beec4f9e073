# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per part; each TEST becomes its own ctest entry.
add_executable(dem_tests
  dem/test_normal_impact.cc
  dem/test_oblique_impact.cc
  dem/test_geometry.cc
  dem/test_resting_bed.cc
  dem/test_determinism.cc
)
target_link_libraries(dem_tests PRIVATE ratchet_dem GTest::gtest_main)
gtest_discover_tests(dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dem)

add_executable(coupling_tests coupling/test_bad_input.cc)
target_link_libraries(coupling_tests PRIVATE ratchet_jobs GTest::gtest_main)
gtest_discover_tests(coupling_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS coupling)
