// SPDX-License-Identifier: MIT
#pragma once
// Fine search against the base and the vertical walls, and grain-wall contact forces.

#include "dem/contact_forces.h"

namespace ratchet::dem {

/// Sidewall and end-wall forces for grains [begin, end), into the scratch loads; one force per
/// touched wall feature.
void compute_wall_forces(const GrainStore& g, const NeighbourList& nl, const PackedState& packed,
                         const ContactTable& table, const ChannelGeometry& geometry,
                         ForceFlags flags, std::uint32_t begin, std::uint32_t end,
                         ThreadScratch& scratch);

/// Base-plane forces of the first n grains of a chunk (species from `species`, indexed like
/// the chunk), added to its forces and torques.
void compute_base_forces(StateChunk& chunk, std::size_t n, const Species* species,
                         const ContactTable& table, ForceFlags flags, ThreadScratch& scratch);

} // namespace ratchet::dem
