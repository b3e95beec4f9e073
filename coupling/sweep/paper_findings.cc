// SPDX-License-Identifier: MIT
#include "coupling/sweep/paper_findings.h"

#include "coupling/prediction/prediction.h"

#include <algorithm>
#include <cmath>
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

/// `r` on the frequencies `common` only (a subset of its own), its optimum found again.
DesignResult on(const DesignResult& r, const std::vector<double>& common) {
  DesignResult c{r.design, {}, {}, 0, -1};
  for (std::size_t k = 0; k < r.rpm.size(); ++k)
    if (std::find(common.begin(), common.end(), r.rpm[k]) != common.end()) {
      c.rpm.push_back(r.rpm[k]);
      c.sigma.push_back(std::isfinite(r.sigma[k]) ? r.sigma[k] : -1.0);
      c.best_sigma = std::max(c.best_sigma, c.sigma.back());
    }
  c.best_frequency = best_frequency(c.rpm, c.sigma);
  return c;
}

/// Whether `ok(reference, next)` holds along every group, each group compared on the
/// frequencies all its designs cover; the reference is the previous design, or with
/// `against_zero` the design whose axis value is 0 (groups without one are left out). With
/// `optimum_inside`, a group whose optimum lies at an end of its common range is left out:
/// the optimum may lie beyond. Evidence "axis value: quantity".
Finding along(const std::vector<DesignResult>& results, const std::string& name,
              const std::string& statement, const std::string& axis_name,
              const std::function<double&(Design&)>& axis, const std::string& quantity_name,
              const std::function<double(const DesignResult&)>& quantity,
              const std::function<bool(double, double)>& ok, const std::string& unavailable,
              bool against_zero = false, bool optimum_inside = false) {
  Finding f{name, statement, "not checkable", unavailable};
  bool holds = true, any = false;
  std::string evidence, left_out;
  for (const auto& g : groups_along(results, axis)) {
    Design first = g.front()->design;
    if (against_zero && axis(first) != 0) continue;
    std::vector<double> common = g.front()->rpm;
    for (const DesignResult* r : g) {
      std::vector<double> both;
      for (double n : common)
        if (std::find(r->rpm.begin(), r->rpm.end(), n) != r->rpm.end()) both.push_back(n);
      common = both;
    }
    std::vector<DesignResult> c;
    for (const DesignResult* r : g) c.push_back(on(*r, common));
    const bool inside = std::all_of(c.begin(), c.end(), [](const DesignResult& r) {
      return r.rpm.size() >= 3 && r.best_frequency > r.rpm.front() &&
             r.best_frequency < r.rpm.back();
    });
    std::string line;
    for (std::size_t k = 0; k < c.size(); ++k) {
      Design d = c[k].design;
      line += (k ? ", " : "") + axis_name + " " + number(axis(d)) + ": " + quantity_name + " " +
              number(quantity(c[k]));
    }
    if (common.empty() || (optimum_inside && !inside)) {
      left_out +=
          "; left out (" +
          std::string(common.empty() ? "no common frequency" : "an optimum at a range end") +
          "): " + line;
      continue;
    }
    any = true;
    for (std::size_t k = 1; k < c.size(); ++k)
      if (!ok(quantity(c[against_zero ? 0 : k - 1]), quantity(c[k]))) holds = false;
    char range[64];
    std::snprintf(range, sizeof range, " (%g-%g rpm)", common.front(), common.back());
    evidence += (evidence.empty() ? "" : "; ") + line + range;
  }
  if (!any) {
    f.evidence = unavailable + left_out;
    return f;
  }
  f.evidence = evidence + left_out;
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
      "no two covered designs differ only in the size ratio (calibrate another size ratio)", false,
      true));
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
