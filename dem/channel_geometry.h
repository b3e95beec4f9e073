// SPDX-License-Identifier: MIT
#pragma once
// The multi-trapezium channel: vertical sidewalls given as polylines in the (x, y) plane, a flat
// base at z = 0, closed end walls at y = 0 and y = L_t (or an axially periodic channel).

#include "coupling/base/parameter_registry.h"

#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace ratchet::dem {

struct ChannelParameters {
  std::string layout = "regular";  ///< regular | staggered | polyline file
  int sections = 2;                ///< n
  double section_length = 12.5575; ///< L_s [d_s]; default case: the paper's 60-degree
  double lower_width = 7.0;        ///< l_w [d_s]    section at half scale
  double taper_angle_deg = 60.0;   ///< alpha [degrees], between slanted wall and x
  double offset = 0.0;             ///< l_o [d_s], staggered layout only
  double wall_height = 40.0;       ///< sidewall and end-wall height [d_s]
  bool periodic = false;           ///< axially periodic, no end walls
  std::string sidewall_file;       ///< polyline file for layout = polyline file
  std::string length_unit = "d_s"; ///< unit of the lengths above as written: d_s | mm

  void declare(ParameterRegistry& r);
  /// Throws std::invalid_argument naming the parameter, value and allowed range.
  void validate() const;
  double upper_width() const; ///< u_w = l_w + 2 L_s cot(alpha)
};

/// Sidewall polylines, each running from y = 0 to y = L_t with y never decreasing (a step is two
/// vertices at one y), and where each vertex came from, so that errors can point at it.
struct Sidewalls {
  std::vector<std::pair<double, double>> left, right; ///< (x, y) vertices [d_s]
  std::string file;                         ///< the polyline file; empty when built in code
  std::vector<int> left_lines, right_lines; ///< file line of each vertex; empty when built in code
};

struct WallSegment {
  double ax, ay, bx, by; ///< end points
  double tx, ty, len;    ///< unit tangent and length
  int va, vb;            ///< vertex ids of the end points (shared by joined segments)
};

class ChannelGeometry {
public:
  explicit ChannelGeometry(const ChannelParameters& p);
  /// Build from explicit sidewall polylines, each running from y = 0 to y = L_t. Both
  /// constructors throw std::invalid_argument for walls that are not finite, fold back (y
  /// decreasing), end at different y or cross or touch each other anywhere.
  ChannelGeometry(std::vector<std::pair<double, double>> left,
                  std::vector<std::pair<double, double>> right, int sections, double wall_height,
                  bool periodic);

  const std::vector<WallSegment>& segments() const { return segments_; }
  double length() const { return length_; }                     ///< L_t
  double section_length() const { return length_ / sections_; } ///< L_s
  int sections() const { return sections_; }
  double wall_height() const { return wall_height_; }
  bool periodic() const { return periodic_; }
  double x_min() const { return x_min_; }
  double x_max() const { return x_max_; }

  double left_x(double y) const;  ///< x of the left sidewall at y (right-continuous at steps)
  double right_x(double y) const; ///< x of the right sidewall at y
  double width(double y) const { return right_x(y) - left_x(y); }
  /// Base area between y0 and y1 (exact for polylines).
  double area(double y0, double y1) const;
  /// Whether a point of the (x, y) plane lies inside the channel footprint.
  bool contains(double x, double y) const;
  /// Minimum distance from (x, y) to any sidewall, end wall or step (diagnostic, slow).
  double wall_distance(double x, double y) const;
  /// Axial positions of all sidewall vertices (steps, stagger offsets, polyline corners),
  /// sorted: where the width jumps or kinks.
  std::vector<double> width_breaks() const;
  /// Wrap an axial coordinate into [0, L_t) for periodic channels; identity otherwise.
  double wrap(double y) const;

private:
  void build(Sidewalls walls);
  static double polyline_x(const std::vector<std::pair<double, double>>& p, double y);

  std::vector<std::pair<double, double>> left_, right_;
  std::vector<WallSegment> segments_;
  double length_ = 0, wall_height_ = 0, x_min_ = 0, x_max_ = 0;
  int sections_ = 1;
  bool periodic_ = false;
};

/// Sawtooth sidewall x(y) = sign * w(y)/2 of a regular channel shifted axially by `shift`,
/// as polyline vertices over [0, L_t]; steps back to l_w at y = shift + k L_s.
std::vector<std::pair<double, double>> sawtooth_polyline(double lower_width, double upper_width,
                                                         double section_length, int sections,
                                                         double shift, double sign, bool periodic);

/// Read "left x y" / "right x y" lines, x and y finite numbers in d_s ('#' starts a comment).
/// Throws std::invalid_argument naming the file and the line of malformed input.
Sidewalls read_polyline_file(const std::string& path);

/// Helpers of the input-file readers (sidewall polylines here, state files in initial_state.cc);
/// values from files go into messages through ratchet::printable_line, cut to 60 bytes.
namespace input_text {
/// How much of a value read from a file a message quotes [bytes].
constexpr std::size_t value_chars = 60;
/// The number a whole token spells (strtod syntax, so inf and nan too: callers reject
/// non-finite values with their own message); empty if the token is no number.
std::optional<double> parse_number(const std::string& token);
/// The whitespace-separated words of a line.
std::vector<std::string> words(const std::string& line);
} // namespace input_text

} // namespace ratchet::dem
