# SPDX-License-Identifier: MIT
# The two-layer depth-averaged segregation model: deal.II finite elements, SUNDIALS ARKode.
add_library(ratchet_continuum
  closures.cc
  layer_diagnostics.cc
  time_integration.cc
  two_layer_model.cc
)
# The parameter registry interface is shared with the DEM core (a header without deal.II).
target_include_directories(ratchet_continuum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                    ${PROJECT_SOURCE_DIR}/dem)
target_include_directories(ratchet_continuum SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(ratchet_continuum PUBLIC ${DEAL_II_LIBRARIES_RELEASE} MPI::MPI_C)
