# SPDX-License-Identifier: MIT
# The DEM core: plain C++ with OpenMP (and zlib for checkpoint checksums), no deal.II, no HDF5. One file per pipeline stage.
set(dem_sources
  broad_search.cc
  channel_geometry.cc
  checkpoint.cc
  contact_forces.cc
  contact_law.cc
  dem_system.cc
  diagnostics.cc
  grain_store.cc
  initial_state.cc
  interfacial_pressure.cc
  layer_profile.cc
  packed_state.cc
  pair_forces.cc
  run.cc
  run_diagnostics.cc
  shaking.cc
  wall_forces.cc
)
function(add_dem_library name native)
  add_library(${name} ${dem_sources})
  target_link_libraries(${name} PUBLIC ratchet_base OpenMP::OpenMP_CXX PRIVATE ZLIB::ZLIB)
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O3 -fno-math-errno>)
  if(native)
    target_compile_options(${name} PRIVATE -march=native)
  endif()
endfunction()

# The production core: with RATCHET_NATIVE the AVX-512 kernels where the CPU has them.
add_dem_library(ratchet_dem ${RATCHET_NATIVE})
# The same sources without -march: the scalar kernels, built so that the oracle tests check
# both code paths on any machine.
add_dem_library(ratchet_dem_scalar OFF)
