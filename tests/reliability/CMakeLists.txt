# SPDX-License-Identifier: MIT
# Issue 11, "Nothing lost, nothing crashes": the ratchet executable against a corpus of bad
# inputs and faults (corpus/cases.txt), fuzzed inputs, kill -9 and resume, write failures and
# lost grains. The tests spawn the executable; only the fuzz test also calls the library
# in-process. Tests that do not need the library do not link it, so that each of the many
# corpus test processes starts at once.
find_package(nlohmann_json 3.10 REQUIRED)

set(reliability_definitions
    RATCHET_EXE="$<TARGET_FILE:ratchet>"
    RATCHET_RELIABILITY_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    # Runs shared by the test processes of a build (made once, keyed by the executable).
    RATCHET_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures")

ratchet_add_tests(reliability_corpus_tests LABEL unit SOURCES test_corpus.cc)
# One test per manifest line, listed at build time: a changed manifest rebuilds the binary.
set_property(SOURCE test_corpus.cc APPEND PROPERTY OBJECT_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/corpus/cases.txt)
ratchet_add_tests(reliability_fuzz_tests LABEL unit DEALII LIBS ratchet_jobs
  SOURCES test_fuzz.cc)
ratchet_add_tests(reliability_kill_resume_tests LABEL verification
  LIBS ${HDF5_C_LIBRARIES} MPI::MPI_C nlohmann_json::nlohmann_json SOURCES test_kill_resume.cc)
target_include_directories(reliability_kill_resume_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
ratchet_add_tests(reliability_write_failure_tests LABEL verification
  SOURCES test_write_failure.cc)
ratchet_add_tests(reliability_grains_lost_tests LABEL verification
  LIBS nlohmann_json::nlohmann_json SOURCES test_grains_lost.cc)

foreach(t reliability_corpus_tests reliability_fuzz_tests reliability_kill_resume_tests
          reliability_write_failure_tests reliability_grains_lost_tests)
  target_compile_definitions(${t} PRIVATE ${reliability_definitions})
  add_dependencies(${t} ratchet)
endforeach()
