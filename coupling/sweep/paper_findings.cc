// SPDX-License-Identifier: MIT
#include "coupling/sweep/paper_findings.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <tuple>

namespace ratchet {

int local_maxima(const std::vector<double>& s) {
  int count = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const bool left = k == 0 || s[k] > s[k - 1];
    const bool right = k + 1 == s.size() || s[k] > s[k + 1];
    if (left && right && s.size() > 1) ++count;
  }
  return count;
}

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

/// Designs grouped by every axis but one (`axis` returns it); groups with two or more values.
using Key = std::tuple<double, double, int, double, double>;
std::vector<std::vector<const DesignResult*>>
groups_along(const std::vector<DesignResult>& results,
             const std::function<double&(Design&)>& axis) {
  std::map<Key, std::vector<const DesignResult*>> groups;
  for (const DesignResult& r : results) {
    if (r.rpm.empty()) continue;
    Design d = r.design;
    axis(d) = 0; // the key ignores the axis
    groups[{d.taper_angle, d.offset, d.sections, d.fill, d.size_ratio}].push_back(&r);
  }
  std::vector<std::vector<const DesignResult*>> out;
  for (auto& [key, g] : groups) {
    if (g.size() < 2) continue;
    std::sort(g.begin(), g.end(), [&](const DesignResult* a, const DesignResult* b) {
      Design x = a->design, y = b->design;
      return axis(x) < axis(y);
    });
    out.push_back(g);
  }
  return out;
}

/// Whether `ok(previous, next)` holds along every group (`against_first`: each against the
/// group's smallest axis value); evidence "axis value: quantity".
Finding along(const std::vector<DesignResult>& results, const std::string& name,
              const std::string& statement, const std::string& axis_name,
              const std::function<double&(Design&)>& axis, const std::string& quantity_name,
              const std::function<double(const DesignResult&)>& quantity,
              const std::function<bool(double, double)>& ok, const std::string& unavailable,
              bool against_first = false) {
  Finding f{name, statement, "not checkable", unavailable};
  const auto groups = groups_along(results, axis);
  if (groups.empty()) return f;
  bool holds = true;
  f.evidence.clear();
  for (const auto& g : groups) {
    if (!f.evidence.empty()) f.evidence += "; ";
    for (std::size_t k = 0; k < g.size(); ++k) {
      Design d = g[k]->design;
      f.evidence += (k ? ", " : "") + axis_name + " " + number(axis(d)) + ": " + quantity_name +
                    " " + number(quantity(*g[k]));
      const DesignResult& reference = *g[against_first ? 0 : k - (k > 0)];
      if (k > 0 && !ok(quantity(reference), quantity(*g[k]))) holds = false;
    }
  }
  f.verdict = holds ? "holds" : "does not hold";
  return f;
}

} // namespace

std::vector<Finding> paper_findings(const std::vector<DesignResult>& results) {
  std::vector<Finding> out;
  {
    Finding f{"unique_optimum", "a unique optimal frequency for segregation", "not checkable",
              "no design has three or more covered frequencies"};
    int checked = 0, unique = 0;
    std::string exceptions;
    for (const DesignResult& r : results) {
      if (r.sigma.size() < 3) continue;
      ++checked;
      const int maxima = local_maxima(r.sigma);
      const auto top = std::max_element(r.sigma.begin(), r.sigma.end()) - r.sigma.begin();
      const bool interior = top > 0 && top + 1 < static_cast<long>(r.sigma.size());
      if (maxima == 1 && interior)
        ++unique;
      else if (exceptions.size() < 400)
        exceptions += "; " + r.design.label() + ": " + std::to_string(maxima) + " maxima" +
                      (interior ? "" : ", the largest at an end of the covered range");
    }
    if (checked > 0) {
      f.verdict = unique == checked ? "holds" : "does not hold";
      f.evidence = std::to_string(unique) + " of " + std::to_string(checked) +
                   " designs have one maximum of sigma_s(N), inside the range" + exceptions;
    }
    out.push_back(f);
  }
  out.push_back(along(
      results, "size_ratio", "the optimal frequency lowers with increase in size ratio", "s_r",
      [](Design& d) -> double& { return d.size_ratio; }, "N_opt",
      [](const DesignResult& r) { return r.best_frequency; },
      [](double previous, double next) { return next < previous; },
      "no two covered designs differ only in the size ratio (calibrate another size ratio)"));
  out.push_back(along(
      results, "taper",
      "segregation is poorer when the sidewalls are more inclined to each "
      "other (smaller taper angle)",
      "alpha", [](Design& d) -> double& { return d.taper_angle; }, "best sigma_s",
      [](const DesignResult& r) { return r.best_sigma; },
      [](double previous, double next) { return next >= previous; },
      "no two covered designs differ only in the taper angle (calibrate another angle)"));
  out.push_back(along(
      results, "offset", "segregation is improved when the sidewalls are axially offset", "l_o",
      [](Design& d) -> double& { return d.offset; }, "best sigma_s",
      [](const DesignResult& r) { return r.best_sigma; },
      [](double previous, double next) { return next > previous; },
      "no two covered designs differ only in the offset (calibrate a staggered channel)", true));
  return out;
}

} // namespace ratchet
