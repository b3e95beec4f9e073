# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# ratchet_add_tests(NAME LABEL tier LIBS targets... SOURCES files... [DEALII])
# One GoogleTest executable; each TEST becomes its own ctest entry, named after the part
# (folder/Suite.Test) and labelled with its tier: unit (one function against a closed form or a constructed state,
# < 1 s), verification (physics against theory or an independent oracle), regression (stored
# outputs), slow (> 10 s; still in the README test command). DEM test processes get one
# OpenMP thread: ctest -j2 runs two at once on the 2 CI cores, and spinning barriers suffer
# badly from oversubscription; tests that need threads ask for them.
function(ratchet_add_tests name)
  cmake_parse_arguments(T "DEALII" "LABEL" "LIBS;SOURCES" ${ARGN})
  get_filename_component(part ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  add_executable(${name} ${T_SOURCES})
  if(T_DEALII)
    ratchet_use_dealii(${name})
    target_link_libraries(${name} ${T_LIBS} GTest::gtest_main)
  else()
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  endif()
  target_compile_definitions(${name} PRIVATE RATCHET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One label a test (gtest_discover_tests flattens a list-valued property); the part is in
  # the name: dem/..., continuum/..., coupling/...
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${part}/"
                       PROPERTIES LABELS ${T_LABEL} ENVIRONMENT OMP_NUM_THREADS=1)
endfunction()

add_subdirectory(dem)
add_subdirectory(continuum)
add_subdirectory(coupling)
add_subdirectory(regression)
add_subdirectory(reliability)

# Every shipped case must parse and pass the cross-parameter checks.
file(GLOB_RECURSE case_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/*.prm)
foreach(case_file ${case_files})
  file(RELATIVE_PATH name ${PROJECT_SOURCE_DIR}/cases ${case_file})
  # Cases under cases/continuum/ are continuum cases, a calibration's parameters.prm (under a
  # calibration/ or calibration-*/ folder) a calibrate case; all others are DEM cases.
  set(model dem)
  if(name MATCHES "^continuum/")
    set(model continuum)
  elseif(name MATCHES "calibration(-[^/]*)?/")
    set(model calibrate)
  endif()
  add_test(NAME case_valid/${name} COMMAND ratchet ${model} ${case_file} --validate)
  set_tests_properties(case_valid/${name} PROPERTIES LABELS unit)
endforeach()

# Benchmarks: built, never run by ctest (see docs/benchmarks.md).
add_executable(dem_benchmark benchmarks/dem_benchmark.cc)
target_link_libraries(dem_benchmark PRIVATE ratchet_dem)
add_executable(continuum_benchmark benchmarks/continuum_benchmark.cc)
ratchet_use_dealii(continuum_benchmark)
target_link_libraries(continuum_benchmark ratchet_coupling)
target_compile_definitions(continuum_benchmark PRIVATE RATCHET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
