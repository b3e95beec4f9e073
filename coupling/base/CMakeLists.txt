# SPDX-License-Identifier: MIT
# What both models share: the parameter registry interface, the parameter error, units, atomic
# files, wall clock, least-squares fits and block averages. No deal.II.
add_library(ratchet_base atomic_file.cc block_average.cc input_file.cc least_squares.cc
                         parameter_error.cc)
target_link_libraries(ratchet_base PRIVATE Eigen3::Eigen)
