# SPDX-License-Identifier: MIT
# Tests of the two-layer model (deal.II + SUNDIALS).
ratchet_add_tests(continuum_unit_tests LABEL unit DEALII LIBS ratchet_continuum
  SOURCES test_closures_and_channel.cc test_layer_diagnostics.cc test_closure_table_input.cc)
ratchet_add_tests(continuum_verification_tests LABEL verification DEALII LIBS ratchet_continuum
  SOURCES test_steady_states.cc test_transients.cc test_manufactured.cc test_stress.cc
  test_mobility_coupling.cc)
