// SPDX-License-Identifier: MIT
#include "dem/channel_geometry.h"

#include "coupling/base/units.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ratchet::dem {

void ChannelParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "channel");
  r.add_choice("layout", layout, {"regular", "staggered", "polyline file"},
               "regular: both sidewalls in phase; staggered: the right sidewall pattern is offset "
               "axially by 'offset'; polyline file: sidewalls read from 'sidewall file'.");
  r.add("sections", sections, "-", 1, 1000,
        "Number n of trapezoidal sections (1: single trapezium).");
  r.add("section length", section_length, "d_s or mm", 1.0, 1e4, "Axial length L_s of a section.");
  r.add("lower width", lower_width, "d_s or mm", 1.0, 1e4,
        "Width l_w at the narrow end of a section.");
  r.add("taper angle", taper_angle_deg, "degrees", 1.0, 89.0,
        "Angle alpha between a slanted sidewall and the shaking direction x; "
        "u_w = l_w + 2 L_s cot(alpha).");
  r.add("offset", offset, "d_s or mm", 0.0, 1e4,
        "Axial offset l_o of the right sidewall pattern (staggered layout), 0 <= l_o <= L_s/2.");
  r.add("wall height", wall_height, "d_s or mm", 0.5, 1e4,
        "Height of side and end walls. Grains are kicked to z of about 25 at 105 rpm; 40 keeps "
        "them in.");
  r.add("periodic", periodic, "Axially periodic channel (whole sections, no end walls).");
  r.add_choice("length unit", length_unit, {"d_s", "mm"},
               "Unit of section length, lower width, offset, wall height and shaking/amplitude "
               "as written in this file. mm: converted once, on reading, with shaking/small "
               "grain diameter (the allowed ranges above apply to the numbers as written). "
               "Polyline files are always in d_s.");
  r.add_text("sidewall file", sidewall_file,
             "Polyline file for layout = polyline file: lines 'left x y' or 'right x y' in d_s, "
             "y running from 0 to L_t.");
}

void ChannelParameters::validate() const {
  if (layout == "staggered" && offset > 0.5 * section_length)
    throw std::invalid_argument(
        "channel/offset = " + std::to_string(offset) +
        " is outside the allowed range [0, L_s/2 = " + std::to_string(0.5 * section_length) + "]");
  if (layout == "polyline file" && sidewall_file.empty())
    throw std::invalid_argument(
        "channel/sidewall file is empty but layout = polyline file needs a file");
}

double ChannelParameters::upper_width() const {
  return lower_width +
         2.0 * section_length / std::tan(units::radians_from_degrees(taper_angle_deg));
}

std::vector<std::pair<double, double>> sawtooth_polyline(double lw, double uw, double ls, int n,
                                                         double shift, double sign, bool periodic) {
  const double total = ls * n;
  auto half_width = [&](double y) {
    double phase = std::fmod(y - shift, ls);
    if (phase < 0) phase += ls;
    return 0.5 * (lw + (uw - lw) * phase / ls);
  };
  std::vector<std::pair<double, double>> p;
  // Steps at y = shift + k L_s; a step at y = 0 belongs to the periodic wall only.
  std::vector<double> steps;
  for (int k = -1; k <= n + 1; ++k) {
    const double y = shift + k * ls;
    const bool inside =
        periodic ? (y >= -1e-12 && y < total - 1e-12) : (y > 1e-12 && y < total - 1e-12);
    if (inside) steps.push_back(std::max(0.0, y));
  }
  if (steps.empty() || steps.front() > 1e-12) p.emplace_back(sign * half_width(0.0), 0.0);
  for (double y : steps) {
    p.emplace_back(sign * 0.5 * uw, y);
    p.emplace_back(sign * 0.5 * lw, y);
  }
  // Value just below L_t: the end of the last slanted stretch.
  double phase_end = std::fmod(total - shift, ls);
  if (phase_end < 1e-12) phase_end = ls;
  p.emplace_back(sign * 0.5 * (lw + (uw - lw) * phase_end / ls), total);
  return p;
}

void read_polyline_file(const std::string& path, std::vector<std::pair<double, double>>& left,
                        std::vector<std::pair<double, double>>& right) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("channel/sidewall file = " + path + " cannot be opened");
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string side;
    double x, y;
    if (!(ls >> side)) continue;
    if (!(ls >> x >> y) || (side != "left" && side != "right"))
      throw std::invalid_argument("channel/sidewall file = " + path + ": line " +
                                  std::to_string(lineno) + " is not 'left|right x y'");
    (side == "left" ? left : right).emplace_back(x, y);
  }
}

ChannelGeometry::ChannelGeometry(const ChannelParameters& p)
    : wall_height_(p.wall_height), sections_(p.sections), periodic_(p.periodic) {
  p.validate();
  std::vector<std::pair<double, double>> left, right;
  if (p.layout == "polyline file") {
    read_polyline_file(p.sidewall_file, left, right);
  } else {
    const double uw = p.upper_width();
    const double shift = p.layout == "staggered" ? p.offset : 0.0;
    left = sawtooth_polyline(p.lower_width, uw, p.section_length, p.sections, 0.0, -1.0, periodic_);
    right =
        sawtooth_polyline(p.lower_width, uw, p.section_length, p.sections, shift, 1.0, periodic_);
  }
  build(std::move(left), std::move(right));
}

ChannelGeometry::ChannelGeometry(std::vector<std::pair<double, double>> left,
                                 std::vector<std::pair<double, double>> right, int sections,
                                 double wall_height, bool periodic)
    : wall_height_(wall_height), sections_(sections), periodic_(periodic) {
  build(std::move(left), std::move(right));
}

void ChannelGeometry::build(std::vector<std::pair<double, double>> left,
                            std::vector<std::pair<double, double>> right) {
  auto check = [](const std::vector<std::pair<double, double>>& p, const char* side) {
    if (p.size() < 2)
      throw std::invalid_argument(std::string("channel: the ") + side +
                                  " sidewall needs at least two points");
    if (std::abs(p.front().second) > 1e-9)
      throw std::invalid_argument(std::string("channel: the ") + side +
                                  " sidewall must start at y = 0");
    for (std::size_t k = 1; k < p.size(); ++k)
      if (p[k].second < p[k - 1].second)
        throw std::invalid_argument(std::string("channel: the ") + side +
                                    " sidewall must be non-decreasing in y");
  };
  check(left, "left");
  check(right, "right");
  length_ = left.back().second;
  if (std::abs(right.back().second - length_) > 1e-9)
    throw std::invalid_argument("channel: both sidewalls must end at the same y = L_t");
  left_ = std::move(left);
  right_ = std::move(right);

  // Vertices are shared between joined segments so that a contact at a joint is counted once.
  std::vector<std::pair<double, double>> v;
  auto add_chain = [&](const std::vector<std::pair<double, double>>& p, bool reverse) {
    std::vector<int> ids;
    for (std::size_t k = 0; k < p.size(); ++k) {
      v.push_back(reverse ? p[p.size() - 1 - k] : p[k]);
      ids.push_back(static_cast<int>(v.size()) - 1);
    }
    return ids;
  };
  auto add_segment = [&](int a, int b) {
    WallSegment s;
    s.ax = v[a].first, s.ay = v[a].second, s.bx = v[b].first, s.by = v[b].second;
    s.len = std::hypot(s.bx - s.ax, s.by - s.ay);
    if (s.len < 1e-12) return;
    s.tx = (s.bx - s.ax) / s.len, s.ty = (s.by - s.ay) / s.len;
    s.va = a, s.vb = b;
    segments_.push_back(s);
  };
  // Closed channel: one loop left wall up, far end wall, right wall down, near end wall.
  const auto l_ids = add_chain(left_, false);
  const auto r_ids = add_chain(right_, true);
  for (std::size_t k = 0; k + 1 < l_ids.size(); ++k) add_segment(l_ids[k], l_ids[k + 1]);
  if (!periodic_) add_segment(l_ids.back(), r_ids.front());
  for (std::size_t k = 0; k + 1 < r_ids.size(); ++k) add_segment(r_ids[k], r_ids[k + 1]);
  if (!periodic_) add_segment(r_ids.back(), l_ids.front());

  x_min_ = 1e300, x_max_ = -1e300;
  for (auto& p : v) x_min_ = std::min(x_min_, p.first), x_max_ = std::max(x_max_, p.first);
  for (double y = 0; y < length_; y += 0.25 * section_length())
    if (width(y) <= 0)
      throw std::invalid_argument(
          "channel: the sidewalls cross (width <= 0 at y = " + std::to_string(y) + ")");
}

double ChannelGeometry::polyline_x(const std::vector<std::pair<double, double>>& p, double y) {
  // Last vertex with y_k <= y among non-degenerate stretches: right-continuous at steps.
  if (y <= p.front().second) {
    std::size_t k = 0; // a step at y = 0 (periodic walls): take its far side
    while (k + 1 < p.size() && p[k + 1].second <= p.front().second) ++k;
    return p[k].first;
  }
  if (y >= p.back().second) return p.back().first;
  auto it =
      std::upper_bound(p.begin(), p.end(), y,
                       [](double yy, const std::pair<double, double>& q) { return yy < q.second; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double dy = b.second - a.second;
  return a.first + (b.first - a.first) * (y - a.second) / dy;
}

double ChannelGeometry::left_x(double y) const {
  return polyline_x(left_, wrap(y));
}
double ChannelGeometry::right_x(double y) const {
  return polyline_x(right_, wrap(y));
}

std::vector<double> ChannelGeometry::width_breaks() const {
  std::vector<double> y;
  for (const auto* wall : {&left_, &right_})
    for (const auto& v : *wall) y.push_back(v.second);
  std::sort(y.begin(), y.end());
  y.erase(std::unique(y.begin(), y.end()), y.end());
  return y;
}

double ChannelGeometry::wrap(double y) const {
  if (!periodic_) return y;
  y = std::fmod(y, length_);
  return y < 0 ? y + length_ : y;
}

double ChannelGeometry::area(double y0, double y1) const {
  // Width is linear between the union of both walls' vertex ordinates.
  std::vector<double> ys{y0, y1};
  for (auto* p : {&left_, &right_})
    for (auto& q : *p)
      if (q.second > y0 && q.second < y1) ys.push_back(q.second);
  std::sort(ys.begin(), ys.end());
  double a = 0;
  for (std::size_t k = 0; k + 1 < ys.size(); ++k) {
    const double ya = ys[k], yb = ys[k + 1];
    if (yb - ya <= 0) continue;
    // Evaluate just inside the interval so that steps are taken from the correct side.
    const double eps = 1e-9 * (yb - ya);
    a += 0.5 * (width(ya + eps) + width(yb - eps)) * (yb - ya);
  }
  return a;
}

bool ChannelGeometry::contains(double x, double y) const {
  if (!periodic_ && (y < 0 || y > length_)) return false;
  return x > left_x(y) && x < right_x(y);
}

double ChannelGeometry::wall_distance(double x, double y) const {
  double best = 1e300;
  // In a periodic channel the walls near one end are also near the other (images).
  const double images[3] = {0.0, -length_, length_};
  for (int k = 0; k < (periodic_ ? 3 : 1); ++k) {
    const double py = wrap(y) - images[k];
    for (const auto& s : segments_) {
      double t = (x - s.ax) * s.tx + (py - s.ay) * s.ty;
      t = std::clamp(t, 0.0, s.len);
      best = std::min(best, std::hypot(x - s.ax - t * s.tx, py - s.ay - t * s.ty));
    }
  }
  return best;
}

} // namespace ratchet::dem
