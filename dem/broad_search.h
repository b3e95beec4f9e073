// SPDX-License-Identifier: MIT
#pragma once
// Verlet lists with a skin: grain pairs (half list) and, per grain, the walls it may touch.
// Rebuilt only after some grain has moved half the skin since the last build.

#include "dem/channel_geometry.h"
#include "dem/grain_store.h"

#include <array>
#include <cstdint>
#include <vector>

namespace ratchet::dem {

struct NeighbourList {
  // Pair candidates of grain i are pair_j[pair_start[i] .. pair_start[i+1]), all with j > i;
  // pair_i repeats i for each, so that the fine search is one flat loop over candidates.
  std::vector<std::uint32_t> pair_start, pair_i, pair_j;
  std::vector<std::int32_t> species; ///< per grain, as int32 (byte gathers do not vectorise)
  std::vector<double> pair_shift;    ///< periodic only: image shift added to y_j
  // Wall candidates of grain i: segment index, with periodic image shift.
  std::vector<std::uint32_t> wall_start;
  std::vector<std::int32_t> wall_index;
  std::vector<double> wall_shift;
  std::vector<std::uint32_t> wall_grains; ///< grains with wall candidates, ascending
  std::vector<double> x0, y0, z0;         ///< positions at the last build
  /// Thread partition of grains, balanced on pair count: thread t owns [split[t], split[t+1]).
  std::vector<std::uint32_t> split;
  std::size_t builds = 0; ///< list builds so far (reported in summary.json)
};

/// Cell-list broad search. Sorts the grains by cell (for memory locality), wraps periodic
/// positions, and fills the lists of candidates within the skin.
class BroadSearch {
public:
  BroadSearch(const ChannelGeometry& geometry, double skin, int threads);
  void build(GrainStore& g, NeighbourList& nl);
  double cell_size() const { return cell_; }

  /// The same, called by every thread of an enclosing parallel region.
  void build_team(GrainStore& g, NeighbourList& nl);

private:
  void sort_into_cells(GrainStore& g);
  void find_pairs(const GrainStore& g);
  void find_walls_and_split(GrainStore& g, NeighbourList& nl);

  const ChannelGeometry& geometry_;
  double skin_;
  int threads_;
  double cell_ = 0, periodic_shift_ = 0;
  std::array<int, 3> grid_{{1, 1, 1}};
  std::vector<std::uint32_t> cell_of_, cell_start_, order_, count_;
  std::vector<std::vector<std::uint32_t>> tj_;
  std::vector<std::vector<double>> tshift_;
};

} // namespace ratchet::dem
