// Static and modal analysis of a section of the line (issue 5): the section is extracted
// (structure/viaduct.h extract_section), built with or without its track (two rails on
// fasteners to the deck, track/rail_track.h), and
//   - statics: KINSOL from rest under a uniform lateral seismic coefficient c (a force
//     c m g on every block): on its monotonic skeleton a block without track goes to
//     F^-1(c m g), so at c = kh it stands at its yield displacement dy;
//   - modes: the undamped modes of the structure at rest (linearised: initial stiffness K1),
//     each block's lateral period taken from the mode where that block's lateral DOF has the
//     largest share, reported beside its Teq. With the tri-linear law the initial period is
//     Teq sqrt(yield_secant_ratio) (0.62 Teq with the default 0.38); with the linear law
//     it is Teq. Modes are of the structure alone (the track's 4 x 2 DOFs per fastener make
//     the dense eigenproblem too large; the fasteners' share of the lateral stiffness is
//     what the statics with track show).
#pragma once

#include <string>
#include <vector>

#include "railquake/integrators/run_summary.h"
#include "railquake/structure/line.h"
#include "railquake/structure/viaduct.h"
#include "railquake/track/rail_track.h"

namespace railquake {

struct SectionAnalysisOptions {
  double seismic_coefficient = 0.3;  // c, lateral static load c m g on every block
  bool track = false;
  RailTrackOptions rails;            // x range set from the section
  ViaductOptions structure;
};

struct SectionBlockReport {
  std::string id;
  BlockType type = BlockType::rigid_frame;
  double x_centre = 0.0, kh = 0.0, teq = 0.0, mass = 0.0;
  double period = 0.0;               // s, from the modes
  double static_displacement = 0.0;  // m, under c m g
  double skeleton_displacement = 0.0;  // m, F^-1(c m g) on the block's skeleton alone
};

struct SectionReport {
  Line section;
  RunSummary statics;
  std::string modal_message;  // empty when the modes were computed
  std::vector<SectionBlockReport> blocks;
  int dofs = 0;
};

SectionReport analyse_section(const Line& line, double x_a, double x_b,
                              const SectionAnalysisOptions& options);

}  // namespace railquake
