# SPDX-License-Identifier: MIT
# Tests of the DEM core (no deal.II).
ratchet_add_tests(dem_unit_tests LABEL unit LIBS ratchet_dem
  SOURCES test_geometry.cc test_interfacial_pressure.cc test_determinism.cc)
ratchet_add_tests(dem_verification_tests LABEL verification LIBS ratchet_dem
  SOURCES test_normal_impact.cc test_oblique_impact.cc test_resting_bed.cc)
