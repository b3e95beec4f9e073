# SPDX-License-Identifier: MIT
# The two-layer depth-averaged segregation model: deal.II finite elements, SUNDIALS ARKode.
add_library(ratchet_continuum
  closures.cc
  layer_diagnostics.cc
  time_integration.cc
  two_layer_model.cc
)
ratchet_use_dealii(ratchet_continuum)
target_link_libraries(ratchet_continuum ratchet_base MPI::MPI_C)
