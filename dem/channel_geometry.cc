// SPDX-License-Identifier: MIT
#include "dem/channel_geometry.h"

#include "coupling/base/input_file.h"
#include "coupling/base/parameter_error.h"
#include "coupling/base/units.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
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
             "Polyline file for layout = polyline file (relative to the working directory): "
             "lines 'left x y' or 'right x y' in d_s, y running from 0 to L_t and increasing "
             "along each wall (a step is two points at one y); the walls must not cross or "
             "touch.");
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

namespace input_text {

std::optional<double> parse_number(const std::string& token) {
  if (token.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size()) return std::nullopt;
  return v; // out of range: +-HUGE_VAL, caught by the callers' finiteness test
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream ls(line);
  std::string w;
  while (ls >> w) out.push_back(w);
  return out;
}

} // namespace input_text

Sidewalls read_polyline_file(const std::string& path) {
  const std::string what = "channel/sidewall file = " + printable_line(path, 1000);
  std::ifstream in = open_input_file(what, path);
  Sidewalls walls;
  walls.file = path;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const std::vector<std::string> w = input_text::words(line);
    if (w.empty()) continue;
    const std::string at = what + ", line " + std::to_string(lineno) + ": ";
    if (w.size() != 3 || (w[0] != "left" && w[0] != "right"))
      throw std::invalid_argument(at + "'" + printable_line(line, input_text::value_chars) +
                                  "' is not 'left|right x y'");
    double xy[2];
    for (int k = 0; k < 2; ++k) {
      const auto v = input_text::parse_number(w[1 + k]);
      if (!v)
        throw std::invalid_argument(at + (k ? "y" : "x") + " = '" +
                                    printable_line(w[1 + k], input_text::value_chars) +
                                    "' is not a number");
      if (!std::isfinite(*v))
        throw std::invalid_argument(at + (k ? "y" : "x") + " = " +
                                    printable_line(w[1 + k], input_text::value_chars) +
                                    " is not a finite number");
      xy[k] = *v;
    }
    const bool left = w[0] == "left";
    (left ? walls.left : walls.right).emplace_back(xy[0], xy[1]);
    (left ? walls.left_lines : walls.right_lines).push_back(lineno);
  }
  return walls;
}

namespace {

enum class Side { left, right };
const char* side_name(Side s) {
  return s == Side::left ? "left" : "right";
}
const std::vector<std::pair<double, double>>& vertices(const Sidewalls& w, Side s) {
  return s == Side::left ? w.left : w.right;
}

/// Who the walls belong to, as the start of a message.
std::string walls_context(const Sidewalls& w) {
  return w.file.empty() ? std::string("channel")
                        : "channel/sidewall file = " + printable_line(w.file, 1000);
}

/// Vertices a..b of a wall as the user knows them: file lines, or vertex numbers from 1.
std::string where(const Sidewalls& w, Side s, std::size_t a, std::size_t b) {
  const std::vector<int>& lines = s == Side::left ? w.left_lines : w.right_lines;
  const bool from_file = lines.size() == vertices(w, s).size();
  const long first = from_file ? lines[a] : static_cast<long>(a) + 1;
  const long last = from_file ? lines[b] : static_cast<long>(b) + 1;
  const std::string wall = std::string(side_name(s)) + " wall ";
  if (first == last) return wall + (from_file ? "line " : "vertex ") + std::to_string(first);
  return wall + (from_file ? "lines " : "vertices ") + std::to_string(first) + "-" +
         std::to_string(last);
}

/// Largest sidewall coordinate [d_s]: the longest channel the parameters allow (1000 sections
/// of 1e4 d_s), so that widths, lengths and areas stay finite.
constexpr double kMaxCoordinate = 1e7;

/// One wall on its own: at least two finite vertices, from y = 0, y never decreasing, at most
/// two vertices at one y (a step; a third would run back along x).
void check_wall_shape(const Sidewalls& w, Side s) {
  const auto& p = vertices(w, s);
  const std::string context = walls_context(w) + ": the " + side_name(s) + " sidewall";
  if (p.size() < 2)
    throw std::invalid_argument(context + " has " + std::to_string(p.size()) +
                                " point(s); it needs at least two, from y = 0 to y = L_t");
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!std::isfinite(p[k].first) || !std::isfinite(p[k].second))
      throw std::invalid_argument(context + " has a non-finite point (" + where(w, s, k, k) + ")");
    if (std::abs(p[k].first) > kMaxCoordinate || std::abs(p[k].second) > kMaxCoordinate)
      throw std::invalid_argument(context + " has the point (" + format_number(p[k].first) + ", " +
                                  format_number(p[k].second) + ") (" + where(w, s, k, k) +
                                  "), outside the allowed range [-1e7, 1e7] d_s");
  }
  if (std::abs(p.front().second) > 1e-9)
    throw std::invalid_argument(context + " must start at y = 0, not y = " +
                                format_number(p.front().second) + " (" + where(w, s, 0, 0) + ")");
  for (std::size_t k = 1; k < p.size(); ++k) {
    if (p[k].second < p[k - 1].second)
      throw std::invalid_argument(
          context + " folds back: y = " + format_number(p[k].second) +
          " after y = " + format_number(p[k - 1].second) + " (" + where(w, s, k - 1, k) +
          "); y must increase along a wall (a step is two points at one y)");
    if (k >= 2 && p[k].second == p[k - 1].second && p[k].second == p[k - 2].second)
      throw std::invalid_argument(context +
                                  " has three points at y = " + format_number(p[k].second) + " (" +
                                  where(w, s, k - 2, k) + "); a step is two points at one y");
  }
}

/// A wall at one axial position y: the x it arrives with (from y-), the x it leaves with (y+),
/// the x range it covers there (a step covers an interval) and the vertices that define it.
struct WallAt {
  double in = 0, out = 0, min = 0, max = 0;
  std::size_t first = 0, last = 0;
};
WallAt wall_at(const std::vector<std::pair<double, double>>& p, double y) {
  auto lo =
      std::lower_bound(p.begin(), p.end(), y,
                       [](const std::pair<double, double>& q, double yy) { return q.second < yy; });
  auto hi =
      std::upper_bound(p.begin(), p.end(), y,
                       [](double yy, const std::pair<double, double>& q) { return yy < q.second; });
  WallAt w;
  if (lo == hi && (hi == p.begin() || hi == p.end())) { // beyond an end, by less than 1e-9
    w.first = w.last = hi == p.begin() ? 0 : p.size() - 1;
    w.in = w.out = w.min = w.max = p[w.first].first;
    return w;
  }
  if (lo != hi) { // vertices at y
    w.first = static_cast<std::size_t>(lo - p.begin());
    w.last = static_cast<std::size_t>(hi - p.begin()) - 1;
    w.in = p[w.first].first, w.out = p[w.last].first;
    w.min = std::min(w.in, w.out), w.max = std::max(w.in, w.out);
    return w;
  }
  // Inside the segment (hi - 1, hi): a wall runs from y = 0 to L_t, so both exist.
  w.first = static_cast<std::size_t>(hi - p.begin()) - 1, w.last = w.first + 1;
  const auto& a = p[w.first];
  const auto& b = p[w.last];
  w.in = w.out = w.min = w.max =
      a.first + (b.first - a.first) * (y - a.second) / (b.second - a.second);
  return w;
}

/// Exact test that the walls keep apart. Between consecutive vertex ordinates of either wall
/// both walls are straight, so the width is linear there and positive throughout if it is
/// positive at both ends (taken from inside the interval); those end values are the x each wall
/// arrives or leaves with at the vertex ordinates, which the x ranges there include. So the
/// walls cross or touch somewhere if and only if, at some vertex ordinate, the left wall's x
/// range reaches the right wall's. The first such place is reported, with the crossing point
/// inside the interval before it where the width changes sign there.
void check_walls_apart(const Sidewalls& w) {
  std::vector<double> ys;
  for (const auto* p : {&w.left, &w.right})
    for (const auto& q : *p) ys.push_back(q.second);
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  for (std::size_t k = 0; k < ys.size(); ++k) {
    const WallAt l = wall_at(w.left, ys[k]), r = wall_at(w.right, ys[k]);
    if (l.max < r.min) continue;
    // At y itself (a vertex or a step reaches the other wall), or strictly inside the interval
    // before it, where the width changes sign: there the segments are named.
    double y = ys[k];
    bool cross = l.max > r.min;
    WallAt ls = l, rs = r;
    if (const double after = r.in - l.in; k > 0 && after < 0) {
      const WallAt lp = wall_at(w.left, ys[k - 1]), rp = wall_at(w.right, ys[k - 1]);
      const double before = rp.out - lp.out; // > 0: checked at ys[k - 1]
      y = ys[k - 1] + (ys[k] - ys[k - 1]) * before / (before - after);
      cross = true;
      const double mid = 0.5 * (ys[k - 1] + ys[k]);
      ls = wall_at(w.left, mid), rs = wall_at(w.right, mid);
    }
    throw std::invalid_argument(walls_context(w) + ": the sidewalls " +
                                (cross ? "cross" : "touch") + " at y = " + format_number(y) + " (" +
                                where(w, Side::left, ls.first, ls.last) + ", " +
                                where(w, Side::right, rs.first, rs.last) +
                                "); the left wall must stay left of the right one everywhere");
  }
}

} // namespace

ChannelGeometry::ChannelGeometry(const ChannelParameters& p)
    : wall_height_(p.wall_height), sections_(p.sections), periodic_(p.periodic) {
  p.validate();
  Sidewalls walls;
  if (p.layout == "polyline file") {
    walls = read_polyline_file(p.sidewall_file);
  } else {
    const double uw = p.upper_width();
    const double shift = p.layout == "staggered" ? p.offset : 0.0;
    walls.left =
        sawtooth_polyline(p.lower_width, uw, p.section_length, p.sections, 0.0, -1.0, periodic_);
    walls.right =
        sawtooth_polyline(p.lower_width, uw, p.section_length, p.sections, shift, 1.0, periodic_);
  }
  build(std::move(walls));
}

ChannelGeometry::ChannelGeometry(std::vector<std::pair<double, double>> left,
                                 std::vector<std::pair<double, double>> right, int sections,
                                 double wall_height, bool periodic)
    : wall_height_(wall_height), sections_(sections), periodic_(periodic) {
  Sidewalls walls;
  walls.left = std::move(left), walls.right = std::move(right);
  build(std::move(walls));
}

void ChannelGeometry::build(Sidewalls walls) {
  check_wall_shape(walls, Side::left);
  check_wall_shape(walls, Side::right);
  length_ = walls.left.back().second;
  if (std::abs(walls.right.back().second - length_) > 1e-9 || !(length_ > 0))
    throw std::invalid_argument(
        walls_context(walls) +
        ": both sidewalls must end at the same y = L_t > 0 (left at y = " + format_number(length_) +
        ", " + where(walls, Side::left, walls.left.size() - 1, walls.left.size() - 1) +
        "; right at y = " + format_number(walls.right.back().second) + ", " +
        where(walls, Side::right, walls.right.size() - 1, walls.right.size() - 1) + ")");
  check_walls_apart(walls);
  left_ = std::move(walls.left);
  right_ = std::move(walls.right);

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
