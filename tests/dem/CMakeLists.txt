# SPDX-License-Identifier: MIT
# Tests of the DEM core (no deal.II).
ratchet_add_tests(dem_unit_tests LABEL unit LIBS ratchet_dem
  SOURCES test_geometry.cc test_interfacial_pressure.cc test_determinism.cc
          test_run_diagnostics.cc test_input_validation.cc)
ratchet_add_tests(dem_verification_tests LABEL verification LIBS ratchet_dem
  SOURCES test_normal_impact.cc test_oblique_impact.cc test_resting_bed.cc)

# Diagnostics on constructed states, and the CSV initial state.
ratchet_add_tests(dem_diagnostics_tests LABEL unit LIBS ratchet_dem
  SOURCES test_diagnostics.cc test_csv_state.cc test_layer_profile.cc)
# Single-grain impacts on vertical, slanted and end walls against the closed forms.
ratchet_add_tests(dem_wall_impact_tests LABEL verification LIBS ratchet_dem Eigen3::Eigen
  SOURCES test_wall_impacts.cc)

# The brute-force contact oracle, once per code path of the DEM core: the production library
# (-march=native, AVX-512 kernels where the CPU has them) and the scalar build of the same
# sources. The suite names differ so that the ctest entries do.
ratchet_add_tests(dem_oracle_native_tests LABEL verification LIBS ratchet_dem Eigen3::Eigen
  SOURCES test_contact_oracle.cc)
target_compile_definitions(dem_oracle_native_tests PRIVATE RATCHET_ORACLE_PATH="native"
  RATCHET_ORACLE_SUITE=ContactOracleNative)
ratchet_add_tests(dem_oracle_scalar_tests LABEL verification LIBS ratchet_dem_scalar Eigen3::Eigen
  SOURCES test_contact_oracle.cc)
target_compile_definitions(dem_oracle_scalar_tests PRIVATE RATCHET_ORACLE_PATH="scalar"
  RATCHET_ORACLE_SUITE=ContactOracleScalar)
