// SPDX-License-Identifier: MIT
#pragma once
// All parameters of a DEM run, declared by the modules that use them, plus the checks that
// span several modules (grains that cannot fit, walls below the bed, the state file against
// the case).

#include "coupling/base/parameter_registry.h"
#include "coupling/experiment.h"
#include "dem/contact_law.h"
#include "dem/dem_system.h"
#include "dem/diagnostics.h"
#include "dem/initial_state.h"
#include "dem/run.h"

#include <string>

namespace ratchet {

struct OutputParameters {
  std::string directory = "ratchet-output"; ///< output folder (relative to the working dir)
  bool snapshots = true;                    ///< particle snapshots (HDF5 + XDMF)
  void declare(ParameterRegistry& r);
};

struct DemCase {
  Experiment experiment;
  dem::ContactParameters contact;
  dem::IntegrationParameters integration;
  dem::InitialStateParameters initial;
  dem::DiagnosticsParameters diagnostics;
  dem::RunParameters run;
  OutputParameters output;
  /// Set by prepare once the state file is read and checked (the run reads it once more), and
  /// by a resume, whose state comes from the checkpoint.
  bool state_file_checked = false;

  void declare(ParameterRegistry& r);
  /// Lengths to d_s, then the cross-parameter checks (grains that cannot fit, walls below the
  /// bed, no grains, an averaging window outside the run), and a state file (source = csv or
  /// hdf5) read and checked as the run will read it: its grain counts and its bed. Clamps
  /// integration/threads to the machine's hardware threads, with a note on stdout. Returns the
  /// channel. Nothing is written. Throws ParameterError naming parameter, value and allowed
  /// range.
  dem::ChannelGeometry prepare();
};

} // namespace ratchet
