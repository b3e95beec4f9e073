# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)

# deal.II first: it seeds compiler and build-type caches before project().
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(ratchet VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
# deal_ii_initialize_cached_variables() empties the per-configuration flags (deal.II's own
# targets get theirs from DEAL_II_SETUP_TARGET): without this, Release compiles at -O0.
if(CMAKE_CXX_FLAGS_RELEASE STREQUAL "")
  set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
endif()
if(CMAKE_CXX_FLAGS_DEBUG STREQUAL "")
  set(CMAKE_CXX_FLAGS_DEBUG "-O0 -g")
endif()
option(RATCHET_NATIVE "Tune the DEM core for this CPU (-march=native)" ON)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS C CXX)
set(HDF5_PREFER_PARALLEL TRUE) # the openmpi flavour deal.II links; never mix in the serial one
find_package(HDF5 REQUIRED COMPONENTS C)
# CRC-32 of checkpoints (zlib is already a dependency of HDF5).
find_package(ZLIB REQUIRED)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "Ratchet needs the MPI build of HDF5 (libhdf5-openmpi-dev), as deal.II")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

# Every include is path-qualified from the project root ("dem/grain_store.h"), generated
# headers from the build root ("coupling/version.h").
include_directories(${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})

# Targets that use deal.II get its flags, definitions and the library of the build type (the
# debug library, with its assertions, in a Debug build). deal_ii_setup_target links with the
# plain target_link_libraries signature, so these targets use it too.
function(ratchet_use_dealii target)
  deal_ii_setup_target(${target})
endfunction()

add_subdirectory(coupling/base)
add_subdirectory(dem)
add_subdirectory(continuum)
add_subdirectory(coupling)

enable_testing()
add_subdirectory(tests)
