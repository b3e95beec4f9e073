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
  dem/test_interfacial_pressure.cc
)
target_link_libraries(dem_tests PRIVATE ratchet_dem GTest::gtest_main)
# One thread per test process: ctest -j2 runs two at once on the 2 CI cores, and spinning
# OpenMP barriers suffer badly from oversubscription. Tests that need threads ask for them.
gtest_discover_tests(dem_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS dem ENVIRONMENT OMP_NUM_THREADS=1)

add_executable(coupling_tests coupling/test_bad_input.cc coupling/test_hdf5_output.cc
                              coupling/test_length_unit.cc coupling/test_continuum_job.cc)
ratchet_use_dealii(coupling_tests)
target_link_libraries(coupling_tests ratchet_jobs GTest::gtest_main)
gtest_discover_tests(coupling_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS coupling)

# Every shipped case must parse and pass the cross-parameter checks.
file(GLOB_RECURSE case_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/*.prm)
foreach(case_file ${case_files})
  file(RELATIVE_PATH name ${PROJECT_SOURCE_DIR}/cases ${case_file})
  # Cases under cases/continuum/ are continuum cases; all others are DEM cases.
  set(model dem)
  if(name MATCHES "^continuum/")
    set(model continuum)
  endif()
  add_test(NAME case_valid/${name} COMMAND ratchet ${model} ${case_file} --validate)
  set_tests_properties(case_valid/${name} PROPERTIES LABELS cases)
endforeach()
# The executable's own contract: help, version, and exit code 2 on a usage error.
add_test(NAME cli/help COMMAND ratchet --help)
add_test(NAME cli/version COMMAND ratchet --version)
add_test(NAME cli/unknown_option COMMAND ratchet dem --no-such-option)
set_tests_properties(cli/unknown_option PROPERTIES WILL_FAIL TRUE)

# Benchmarks: built, never run by ctest (see docs/benchmarks.md).
add_executable(dem_benchmark benchmarks/dem_benchmark.cc)
target_link_libraries(dem_benchmark PRIVATE ratchet_dem)

add_executable(continuum_tests continuum/test_steady_states.cc continuum/test_transients.cc
                               continuum/test_closures_and_channel.cc continuum/test_stress.cc
                               continuum/test_layer_diagnostics.cc continuum/test_manufactured.cc)
ratchet_use_dealii(continuum_tests)
target_link_libraries(continuum_tests ratchet_continuum GTest::gtest_main)
gtest_discover_tests(continuum_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS continuum)
add_executable(continuum_benchmark benchmarks/continuum_benchmark.cc)
ratchet_use_dealii(continuum_benchmark)
target_link_libraries(continuum_benchmark ratchet_io)
target_compile_definitions(continuum_benchmark PRIVATE RATCHET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
