// SPDX-License-Identifier: MIT
// What the pair and wall force stages share: contact coefficients per contact type and the
// per-thread accumulators.
#include "dem/contact_forces.h"

#include <algorithm>

namespace ratchet::dem {

ContactTable::ContactTable(const ContactParameters& p, const SpeciesParameters& sp) {
  const double ms = sp.mass(small), mb = sp.mass(big);
  pair[0] = make_coefficients(p, effective_mass(ms, ms));
  pair[1] = make_coefficients(p, effective_mass(ms, mb));
  pair[2] = make_coefficients(p, effective_mass(mb, mb));
  wall[0] = make_coefficients(p, ms);
  wall[1] = make_coefficients(p, mb);
  inv_min_diameter[0] = inv_min_diameter[1] = 1.0; // small diameter is 1
  inv_min_diameter[2] = 1.0 / sp.size_ratio;
}

void ThreadScratch::resize(std::size_t n) {
  load.assign(n, GrainLoad{});
  lo = static_cast<std::uint32_t>(n), hi = 0;
}

void ThreadScratch::clear_scratch() {
  if (hi > lo) std::fill(load.begin() + lo, load.begin() + hi, GrainLoad{});
  lo = static_cast<std::uint32_t>(load.size()), hi = 0;
}

} // namespace ratchet::dem
