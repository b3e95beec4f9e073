// SPDX-License-Identifier: MIT
#pragma once
// Fine search over the Verlet list and grain-grain contact forces.

#include "dem/contact_forces.h"

namespace ratchet::dem {

/// Pair forces for grains [begin, end) owned by the calling thread, into the scratch loads.
void compute_pair_forces(const GrainStore& g, const NeighbourList& nl, const PackedState& packed,
                         const ContactTable& table, bool periodic, ForceFlags flags,
                         std::uint32_t begin, std::uint32_t end, ThreadScratch& scratch);

} // namespace ratchet::dem
