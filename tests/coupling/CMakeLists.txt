# SPDX-License-Identifier: MIT
# Tests of the bridge: parameter files, I/O, jobs and the executable's contract.
ratchet_add_tests(coupling_unit_tests LABEL unit DEALII LIBS ratchet_jobs
  SOURCES test_bad_input.cc test_hdf5_output.cc test_length_unit.cc test_continuum_job.cc
          test_library_runs.cc test_dem_output.cc test_xdmf.cc test_case_validation.cc
          test_calibration_fits.cc test_calibrate_job.cc test_predict_job.cc
          test_verify_job.cc test_sweep_job.cc)

# The executable's contract: each command line gives exactly its documented exit code.
function(cli_test name code)
  add_test(NAME cli/${name}
           COMMAND sh -c "\"$0\" \"$@\" >/dev/null 2>&1; rc=$?; [ $rc -eq ${code} ] || \
                          { echo \"exit code $rc, expected ${code}\"; exit 1; }"
                   $<TARGET_FILE:ratchet> ${ARGN})
  set_tests_properties(cli/${name} PROPERTIES LABELS unit)
endfunction()
cli_test(help 0 --help)
cli_test(version 0 --version)
cli_test(no_command 2)
cli_test(unknown_command 2 frobnicate)
cli_test(unknown_option 2 dem --no-such-option)
cli_test(missing_value 2 dem --set)
cli_test(bad_parameter 2 dem --set "shaking/frequency=-1" --validate)
cli_test(unknown_parameter 2 continuum --set "shaking/no such=1" --validate)
cli_test(valid_default 0 dem --validate)

# A calibration spread over two MPI ranks gives the table of one rank.
add_test(NAME coupling/CalibrateRanks.OneAndTwoRanksGiveTheSameTable
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_ranks.sh $<TARGET_FILE:ratchet>
                 ${CMAKE_CURRENT_BINARY_DIR}/calibrate_ranks)
set_tests_properties(coupling/CalibrateRanks.OneAndTwoRanksGiveTheSameTable
                     PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)

# A verification spread over two MPI ranks gives the comparison of one rank.
add_test(NAME coupling/VerifyRanks.OneAndTwoRanksGiveTheSameComparison
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_ranks.sh $<TARGET_FILE:ratchet>
                 ${CMAKE_CURRENT_BINARY_DIR}/verify_ranks)
set_tests_properties(coupling/VerifyRanks.OneAndTwoRanksGiveTheSameComparison
                     PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)

# A design sweep spread over two MPI ranks gives the sweep of one rank.
add_test(NAME coupling/SweepRanks.OneAndTwoRanksGiveTheSameSweep
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_ranks.sh $<TARGET_FILE:ratchet>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_ranks)
set_tests_properties(coupling/SweepRanks.OneAndTwoRanksGiveTheSameSweep
                     PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1)
