# SPDX-License-Identifier: MIT
# The bridge: the experiment both models share and the DEM-to-continuum mapping, runs as
# library calls (dem_run, continuum_run), the calibration's short runs and fits
# (calibration/), the calibrated model's prediction (prediction/), the I/O formats (io/), the
# jobs behind each subcommand (jobs/) and the executable (app/).
configure_file(version.h.in ${PROJECT_BINARY_DIR}/coupling/version.h @ONLY)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(ratchet_io io/hdf5_output.cc io/json.cc io/parameter_file.cc)
ratchet_use_dealii(ratchet_io)
target_include_directories(ratchet_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(ratchet_io ratchet_dem ratchet_base nlohmann_json::nlohmann_json
                      ${HDF5_C_LIBRARIES} MPI::MPI_C)

add_library(ratchet_coupling
  calibration/calibration_parameters.cc
  calibration/calibration_point.cc
  calibration/closure_fit.cc
  calibration/ranks.cc
  calibration/run_cache.cc
  channel_mapping.cc
  continuum_case.cc
  continuum_run.cc
  dem_case.cc
  dem_run.cc
  experiment.cc
  prediction/closure_smoothing.cc
  prediction/prediction.cc
  sweep/calibration_coverage.cc
  sweep/design_space.cc
  sweep/paper_findings.cc
  verification/dem_side.cc
  verification/verification.cc
)
ratchet_use_dealii(ratchet_coupling)
target_link_libraries(ratchet_coupling ratchet_io ratchet_dem ratchet_continuum)

add_library(ratchet_jobs
  jobs/cached_dem_run.cc
  jobs/calibrate_job.cc
  jobs/calibrate_report.cc
  jobs/continuum_job.cc
  jobs/continuum_report.cc
  jobs/dem_job.cc
  jobs/dem_report.cc
  jobs/job.cc
  jobs/output_folder.cc
  jobs/predict_job.cc
  jobs/sweep_job.cc
  jobs/verify_job.cc
)
ratchet_use_dealii(ratchet_jobs)
target_link_libraries(ratchet_jobs ratchet_coupling)

add_executable(ratchet app/ratchet.cc)
ratchet_use_dealii(ratchet)
target_link_libraries(ratchet ratchet_jobs)
set_target_properties(ratchet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
