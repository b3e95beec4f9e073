# SPDX-License-Identifier: MIT
# The DEM core: plain C++ with Eigen and OpenMP, no deal.II, no HDF5.
add_library(ratchet_dem
  broad_search.cc
  channel_geometry.cc
  checkpoint.cc
  contact_law.cc
  diagnostics.cc
  grain_store.cc
  initial_state.cc
  integrator.cc
  packed_state.cc
  interfacial_pressure.cc
  pair_forces.cc
  run.cc
  shaking.cc
  wall_forces.cc
)
target_include_directories(ratchet_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ratchet_dem PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
target_compile_options(ratchet_dem PRIVATE $<$<CONFIG:Release>:-O3 -fno-math-errno>
  -Wno-maybe-uninitialized) # Eigen 3.4 AVX-512 intrinsics trip GCC 12
if(RATCHET_NATIVE)
  target_compile_options(ratchet_dem PRIVATE -march=native)
endif()
