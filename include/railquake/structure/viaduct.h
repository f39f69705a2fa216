// The structure of a line (or of a section of it) built into a System (model.md section 5):
// each block with DOFs (everything but adjustment girders) is a rigid body with a lateral and
// a yaw DOF on its BlockSupport, driven by its own ground motion delayed by wave passage
// (seismic/wave_passage.h, at the block's centre). An adjustment girder has no DOF: it is
// simply supported on its neighbours' deck ends, half its mass carried by each, and its deck
// moves linearly between them. The deck's lateral position at any x is a DeckPoint (a linear
// combination of DOFs), which is what the rails' fasteners hold (track/rail_track.h).
//
// Per block type (model.md, parameters.md; [E] where estimated):
//   yaw radius r (structure/block_support.h): rigid frame sqrt(80) m (column rows at +-4 and
//   +-12 m), over bridge 15 m and river bridge L/2 (piers at the girder ends), pre/post-run
//   none (lateral only: a 200 m section of average properties has no meaningful yaw);
//   yaw inertia m (L^2 + B^2) / 12 with the deck width B (11.6 m, double track [E]).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "railquake/seismic/ground_motion.h"
#include "railquake/seismic/wave_passage.h"
#include "railquake/structure/block_support.h"
#include "railquake/structure/deck_point.h"
#include "railquake/structure/line.h"
#include "railquake/system/system.h"

namespace railquake {

struct ViaductOptions {
  SupportLaw law = SupportLaw::trilinear;
  double unloading_exponent = 0.4;
  double ultimate_ductility = 10.0;
  double deck_width = 11.6;  // m [E]
  bool yaw = true;           // false: lateral DOFs only
  WavePassage wave;          // direction none = uniform input
  bool IsValid(std::string* error) const;
};

class Viaduct {
 public:
  // Adds DOFs, masses and supports for every block of `line` to `system`. `ground`: the
  // ground acceleration (processed: baseline-corrected); null = no earthquake.
  Viaduct(System& system, const Line& line, const ViaductOptions& options,
          const GroundMotion* ground);

  const Line& line() const { return line_; }
  int num_blocks() const { return static_cast<int>(line_.blocks.size()); }
  bool has_dofs(int block) const { return lateral_[block] >= 0; }
  DofId lateral_dof(int block) const { return lateral_.at(block); }
  DofId yaw_dof(int block) const { return yaw_.at(block); }  // -1: none
  BlockSupport* support(int block) const { return supports_.at(block); }  // null for girders
  double delay(int block) const { return delays_.at(block); }
  double mass(int block) const { return masses_.at(block); }  // with its girder shares

  // The deck's lateral displacement at x (within the line) as a DeckPoint.
  DeckPoint deck_lateral(double x) const;
  double deck_lateral(const std::vector<double>& q, double x) const;
  // Joints between consecutive rows: x, and the kink angle yaw(i + 1) - yaw(i) where a
  // girder's yaw is (its right end - its left end) / length.
  int num_joints() const { return num_blocks() - 1; }
  double joint_x(int joint) const { return line_.blocks.at(joint + 1).x_start; }
  double joint_angle(const std::vector<double>& q, int joint) const;

 private:
  double row_yaw(const std::vector<double>& q, int row) const;
  DeckPoint block_point(int block, double x) const;

  Line line_;
  ViaductOptions options_;
  std::vector<DofId> lateral_, yaw_;
  std::vector<BlockSupport*> supports_;
  std::vector<double> delays_, masses_;
};

// The part of `line` that a coupled run needs: the rows overlapping [x_a, x_b] (widened so
// that it neither starts nor ends on an adjustment girder), with a pre-run before it and a
// post-run after it of `run_length` each, whose properties are the averages (height, mass per
// metre, kh, Teq, ratios, damping) of the rigid frames within run_length before x_a / after
// x_b in the line (or of the section's own first / last ones when there are none). The
// extracted line keeps the original x.
Line extract_section(const Line& line, double x_a, double x_b, double run_length = 200.0);

}  // namespace railquake
