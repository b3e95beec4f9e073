// SPDX-License-Identifier: MIT
#include "dem/broad_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ratchet::dem {

BroadSearch::BroadSearch(const ChannelGeometry& geometry, double skin, int threads)
    : geometry_(geometry), skin_(skin), threads_(std::max(1, threads)) {}

void BroadSearch::build(GrainStore& g, NeighbourList& nl) {
#ifdef _OPENMP
  if (omp_in_parallel()) return build_team(g, nl);
#endif
#pragma omp parallel num_threads(threads_)
  build_team(g, nl);
}

void BroadSearch::build_team(GrainStore& g, NeighbourList& nl) {
#pragma omp single
  sort_into_cells(g);
  find_pairs(g);
#pragma omp single
  find_walls_and_split(g, nl);
}

void BroadSearch::sort_into_cells(GrainStore& g) {
  const std::size_t n = g.size();
  const bool periodic = geometry_.periodic();
  const double L = geometry_.length();
  double r_max = 0, z_lo = 1e300, z_hi = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    r_max = std::max(r_max, g.radius[i]);
    if (periodic) g.y[i] = geometry_.wrap(g.y[i]);
    z_lo = std::min(z_lo, g.z[i]), z_hi = std::max(z_hi, g.z[i]);
  }
  if (n == 0) z_lo = z_hi = 0;
  cell_ = 2.0 * r_max + skin_;
  const double x_lo = geometry_.x_min() - cell_, x_hi = geometry_.x_max() + cell_;
  const int ncx = std::max(1, static_cast<int>((x_hi - x_lo) / cell_));
  const int ncz = std::max(1, std::min(4096, static_cast<int>((z_hi - z_lo) / cell_) + 1));
  int ncy;
  double cy, y_lo;
  if (periodic) {
    ncy = static_cast<int>(L / cell_);
    if (ncy < 3) throw std::invalid_argument("periodic channel shorter than three search cells");
    cy = L / ncy, y_lo = 0;
  } else {
    y_lo = -cell_;
    ncy = std::max(1, static_cast<int>((L + 2 * cell_) / cell_));
    cy = (L + 2 * cell_) / ncy;
  }
  const double cx = (x_hi - x_lo) / ncx, cz = std::max(cell_, (z_hi - z_lo + 1e-9) / ncz);
  auto clampi = [](int v, int hi) { return std::min(std::max(v, 0), hi - 1); };
  auto cell_index = [&](int ix, int iy, int iz) { return (iy * ncx + ix) * ncz + iz; };
  const std::size_t ncells = static_cast<std::size_t>(ncx) * ncy * ncz;

  // Counting sort of grains by cell, y-major: neighbours in space become neighbours in memory.
  cell_of_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int ix = clampi(static_cast<int>((g.x[i] - x_lo) / cx), ncx);
    const int iy = clampi(static_cast<int>(std::floor((g.y[i] - y_lo) / cy)), ncy);
    const int iz = clampi(static_cast<int>((g.z[i] - z_lo) / cz), ncz);
    cell_of_[i] = cell_index(ix, iy, iz);
    ++cell_start_[cell_of_[i] + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  order_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  g.reorder(order_);
  g.resize_forces();
  {
    std::vector<std::uint32_t> sorted_cell(n);
    for (std::size_t k = 0; k < n; ++k) sorted_cell[k] = cell_of_[order_[k]];
    cell_of_.swap(sorted_cell);
  }

  grid_ = {ncx, ncy, ncz};
  periodic_shift_ = periodic ? L : 0;
  tj_.resize(threads_), tshift_.resize(threads_);
  count_.assign(n, 0);
}

void BroadSearch::find_pairs(const GrainStore& g) {
  // Pair candidates: 27-cell stencil, keep j > i so that each pair appears once.
  const std::size_t n = g.size();
  const int ncx = grid_[0], ncy = grid_[1], ncz = grid_[2];
  const bool periodic = periodic_shift_ > 0;
  const double L = periodic_shift_;
  auto cell_index = [&](int ix, int iy, int iz) { return (iy * ncx + ix) * ncz + iz; };
  const double skin = skin_;
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num();
#else
    const int t = 0;
#endif
    auto& js = tj_[t];
    auto& sh = tshift_[t];
    js.clear(), sh.clear();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t c = cell_of_[i];
      const int iz = c % ncz, ix = (c / ncz) % ncx, iy = c / (ncz * ncx);
      std::uint32_t found = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        int jy = iy + dy;
        double shift = 0;
        if (periodic) {
          if (jy < 0) jy += ncy, shift = -L;
          if (jy >= ncy) jy -= ncy, shift = L;
        } else if (jy < 0 || jy >= ncy) {
          continue;
        }
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = ix + dx;
          if (jx < 0 || jx >= ncx) continue;
          for (int dz = -1; dz <= 1; ++dz) {
            const int jz = iz + dz;
            if (jz < 0 || jz >= ncz) continue;
            const std::uint32_t cj = cell_index(jx, jy, jz);
            for (std::uint32_t j = cell_start_[cj]; j < cell_start_[cj + 1]; ++j) {
              if (j <= i) continue;
              const double ddx = g.x[i] - g.x[j], ddy = g.y[i] - g.y[j] - shift,
                           ddz = g.z[i] - g.z[j];
              const double reach = g.radius[i] + g.radius[j] + skin;
              if (ddx * ddx + ddy * ddy + ddz * ddz < reach * reach) {
                js.push_back(j);
                if (periodic) sh.push_back(shift);
                ++found;
              }
            }
          }
        }
      }
      count_[i] = found;
    }
  }
}

void BroadSearch::find_walls_and_split(GrainStore& g, NeighbourList& nl) {
  const std::size_t n = g.size();
  const double skin = skin_;
  const bool periodic = geometry_.periodic();
  const double L = geometry_.length();
  nl.pair_start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) nl.pair_start[i + 1] = nl.pair_start[i] + count_[i];
  nl.pair_j.clear(), nl.pair_shift.clear();
  nl.pair_j.reserve(nl.pair_start[n]);
  // Static schedule gives thread t a contiguous ascending range, so concatenation is in order.
  // A team smaller than threads_ (nested call) leaves the other buffers empty.
  for (int t = 0; t < threads_; ++t) {
    nl.pair_j.insert(nl.pair_j.end(), tj_[t].begin(), tj_[t].end());
    if (periodic) nl.pair_shift.insert(nl.pair_shift.end(), tshift_[t].begin(), tshift_[t].end());
    tj_[t].clear(), tshift_[t].clear();
  }
  nl.species.assign(g.species.begin(), g.species.end());
  nl.pair_i.resize(nl.pair_start[n]);
  for (std::size_t i = 0; i < n; ++i)
    std::fill(nl.pair_i.begin() + nl.pair_start[i], nl.pair_i.begin() + nl.pair_start[i + 1],
              static_cast<std::uint32_t>(i));

  // Wall candidates: sidewall segments within reach (the base needs no list).
  const auto& segs = geometry_.segments();
  const double H = geometry_.wall_height();
  nl.wall_start.assign(n + 1, 0);
  nl.wall_index.clear(), nl.wall_shift.clear(), nl.wall_grains.clear();
  const double shifts[3] = {0.0, -L, L};
  for (std::size_t i = 0; i < n; ++i) {
    const double reach = g.radius[i] + skin;
    if (g.z[i] < H + reach) {
      for (int img = 0; img < (periodic ? 3 : 1); ++img) {
        const double py = g.y[i] - shifts[img];
        for (std::size_t s = 0; s < segs.size(); ++s) {
          const auto& w = segs[s];
          if (py < std::min(w.ay, w.by) - reach || py > std::max(w.ay, w.by) + reach) continue;
          double u = (g.x[i] - w.ax) * w.tx + (py - w.ay) * w.ty;
          u = std::clamp(u, 0.0, w.len);
          const double ex = g.x[i] - w.ax - u * w.tx, ey = py - w.ay - u * w.ty;
          if (ex * ex + ey * ey < reach * reach) {
            nl.wall_index.push_back(static_cast<std::int32_t>(s));
            nl.wall_shift.push_back(shifts[img]);
          }
        }
      }
    }
    nl.wall_start[i + 1] = static_cast<std::uint32_t>(nl.wall_index.size());
    if (nl.wall_start[i + 1] > nl.wall_start[i])
      nl.wall_grains.push_back(static_cast<std::uint32_t>(i));
  }

  // Balance threads on work: pairs plus a constant per grain for integration.
  nl.split.assign(threads_ + 1, 0);
  const double total = static_cast<double>(nl.pair_start[n]) + 2.0 * n;
  std::size_t i = 0;
  for (int t = 1; t < threads_; ++t) {
    const double target = total * t / threads_;
    while (i < n && nl.pair_start[i] + 2.0 * i < target) ++i;
    nl.split[t] = static_cast<std::uint32_t>(i);
  }
  nl.split[threads_] = static_cast<std::uint32_t>(n);

  nl.x0 = g.x, nl.y0 = g.y, nl.z0 = g.z;
  ++nl.builds;
}

} // namespace ratchet::dem
