# SPDX-License-Identifier: MIT
# Coupling layer: parameter files, I/O, the jobs behind each subcommand, and the executable.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)

add_library(ratchet_io
  io/continuum_case.cc
  io/dem_case.cc
  io/hdf5_output.cc
  io/parameter_file.cc
)
target_include_directories(ratchet_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io ${HDF5_INCLUDE_DIRS})
# deal.II 9.4 has no namespaced target; link its release library and its dependencies.
target_include_directories(ratchet_io SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(ratchet_io PUBLIC ratchet_dem ratchet_continuum ${DEAL_II_LIBRARIES_RELEASE} ${HDF5_C_LIBRARIES}
                                        MPI::MPI_C)

add_library(ratchet_jobs continuum_job.cc dem_job.cc run_summary.cc)
target_include_directories(ratchet_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                               ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ratchet_jobs PUBLIC ratchet_io)

add_executable(ratchet app/ratchet.cc)
target_link_libraries(ratchet PRIVATE ratchet_jobs)
set_target_properties(ratchet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
