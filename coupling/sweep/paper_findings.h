// SPDX-License-Identifier: MIT
#pragma once
// The paper's experimental findings (Ansari, Bhateja & Sharma 2022, abstract (a)-(d)) as checks
// on a design sweep's results: a unique optimal N; N_opt falls as the size ratio grows;
// segregation is poorer at smaller taper angles; an axial offset of the sidewalls improves it.
// Each is checked on the designs that differ only in the axis it is about, and is "holds",
// "does not hold" or "not checkable" with the reason.

#include "coupling/sweep/design_space.h"

#include <string>
#include <vector>

namespace ratchet {

/// One design's outcome over N (covered frequencies only).
struct DesignResult {
  Design design;
  std::vector<double> rpm, sigma; ///< the objective sigma_s at each covered N
  double best_frequency = 0;      ///< N_opt (parabola-refined)
  double best_sigma = 0;          ///< the largest sampled sigma_s
};

struct Finding {
  std::string name;      ///< unique_optimum | size_ratio | taper | offset
  std::string statement; ///< the paper's words
  std::string verdict;   ///< holds | does not hold | not checkable
  std::string evidence;  ///< the numbers behind the verdict, or why not checkable
};

/// Local maxima of a sampled curve (an end counts when it exceeds its neighbour).
int local_maxima(const std::vector<double>& sigma);

std::vector<Finding> paper_findings(const std::vector<DesignResult>& results);

} // namespace ratchet
