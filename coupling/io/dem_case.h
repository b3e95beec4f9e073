// SPDX-License-Identifier: MIT
#pragma once
// All parameters of a DEM run, declared by the modules that use them, plus the checks that
// span several modules (grains that cannot fit, walls below the bed).

#include "coupling/base/parameter_registry.h"
#include "dem/channel_geometry.h"
#include "dem/contact_law.h"
#include "dem/dem_system.h"
#include "dem/diagnostics.h"
#include "dem/grain_store.h"
#include "dem/initial_state.h"
#include "dem/run.h"
#include "dem/shaking.h"

#include <string>

namespace ratchet::io {

struct OutputParameters {
  std::string directory = "ratchet-output"; ///< output folder (relative to the working dir)
  bool snapshots = true;                    ///< particle snapshots (HDF5 + XDMF)
  void declare(ParameterRegistry& r);
};

/// Lengths written in mm (channel/length unit) to d_s: the one place where this happens.
void convert_lengths_to_internal_units(dem::ChannelParameters& channel,
                                       dem::ShakingParameters& shaking);

struct DemCase {
  dem::SpeciesParameters species;
  dem::ContactParameters contact;
  dem::ChannelParameters channel;
  dem::ShakingParameters shaking;
  dem::IntegrationParameters integration;
  dem::InitialStateParameters initial;
  dem::DiagnosticsParameters diagnostics;
  dem::RunParameters run;
  OutputParameters output;

  void declare(ParameterRegistry& r);
  /// Lengths given in mm (channel/length unit) to d_s: the one place where this happens.
  void convert_to_internal_units();
  /// Cross-parameter checks; throws ParameterError naming parameter, value and allowed range.
  void validate(const dem::ChannelGeometry& geometry) const;
};

} // namespace ratchet::io
