# SPDX-License-Identifier: MIT
# Coupling layer: parameter files, I/O, the jobs behind each subcommand, and the executable.
configure_file(version.h.in ${PROJECT_BINARY_DIR}/coupling/version.h @ONLY)

add_library(ratchet_io
  io/continuum_case.cc
  io/dem_case.cc
  io/hdf5_output.cc
  io/parameter_file.cc
)
ratchet_use_dealii(ratchet_io)
target_include_directories(ratchet_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(ratchet_io ratchet_dem ratchet_continuum ${HDF5_C_LIBRARIES} MPI::MPI_C)

add_library(ratchet_jobs continuum_job.cc dem_job.cc run_summary.cc)
ratchet_use_dealii(ratchet_jobs)
target_link_libraries(ratchet_jobs ratchet_io)

add_executable(ratchet app/ratchet.cc)
ratchet_use_dealii(ratchet)
target_link_libraries(ratchet ratchet_jobs)
set_target_properties(ratchet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
