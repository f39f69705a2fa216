#include "railquake/study/section_analysis.h"

#include <cmath>
#include <numbers>

#include "railquake/analysis/modal.h"
#include "railquake/elements/external_force.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/seismic/time_function.h"
#include "railquake/system/assembler.h"
#include "railquake/system/constants.h"

namespace railquake {

namespace {

// |d| on the skeleton where F(d) = force (monotonic: inverse of each branch).
double skeleton_inverse(const TrilinearSkeleton& s, double force) {
  const double f = std::abs(force);
  double d;
  if (f <= s.crack_force) d = f / s.k1;
  else if (f <= s.yield_force) d = s.crack_displacement() + (f - s.crack_force) / s.k2;
  else d = s.yield_displacement() + (f - s.yield_force) / s.k3;
  return std::copysign(d, force);
}

}  // namespace

SectionReport analyse_section(const Line& line, double x_a, double x_b,
                              const SectionAnalysisOptions& o) {
  SectionReport rep;
  rep.section = extract_section(line, x_a, x_b);
  System sys;
  Viaduct v(sys, rep.section, o.structure, nullptr);
  for (int i = 0; i < v.num_blocks(); ++i) {
    if (!v.has_dofs(i)) continue;
    sys.add<ExternalForce>(v.lateral_dof(i), make_constant(o.seismic_coefficient * v.mass(i) * kStandardGravity));
  }
  if (o.track) {
    RailTrackOptions r = o.rails;
    r.x_start = rep.section.x_start();
    r.x_end = r.x_start + r.fastener_spacing * std::floor((rep.section.x_end() - r.x_start) / r.fastener_spacing + 1e-9);
    RailTrack track(sys, "rail", r, [&](double x, int, TrackDirection d) {
      return d == TrackDirection::lateral ? v.deck_lateral(x) : DeckPoint{};
    });
    // The track is held by the section; it lives as long as sys (its components are in sys).
  }
  rep.dofs = sys.num_dofs();
  Assembler a(sys);
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
  a.initial_state(y, yp);
  StaticOptions so;
  rep.statics = solve_static_equilibrium(a, so, y, yp);

  // Modes of the structure alone, at rest.
  System s2;
  Viaduct v2(s2, rep.section, o.structure, nullptr);
  Assembler a2(s2);
  std::vector<double> y2(static_cast<std::size_t>(a2.size())), yp2(y2.size());
  a2.initial_state(y2, yp2);
  const ModalResult modes = modal_analysis(a2, 0.0, y2, yp2, {});
  if (!modes.ok()) rep.modal_message = modes.message;

  for (int i = 0; i < v.num_blocks(); ++i) {
    if (!v.has_dofs(i)) continue;
    const StructureBlock& b = rep.section.blocks[static_cast<std::size_t>(i)];
    SectionBlockReport r;
    r.id = b.id;
    r.type = b.type;
    r.x_centre = b.x_centre();
    r.kh = b.kh;
    r.teq = b.teq;
    r.mass = v.mass(i);
    r.static_displacement = y[static_cast<std::size_t>(a.q_index(v.lateral_dof(i)))];
    const BlockSupportParameters& p = v.support(i)->parameters();
    const double force = o.seismic_coefficient * v.mass(i) * kStandardGravity;
    r.skeleton_displacement = p.law == SupportLaw::linear ? force / p.skeleton.secant_yield_stiffness()
                                                          : skeleton_inverse(p.skeleton, force);
    if (modes.ok()) {
      // The retained DOFs are all of s2's, in System order: the lateral DOF's position.
      const DofId dof = v2.lateral_dof(i);
      int row = -1;
      for (int k = 0; k < static_cast<int>(modes.linearised.dof_ids.size()); ++k)
        if (modes.linearised.dof_ids[static_cast<std::size_t>(k)] == dof) row = k;
      double best = -1.0;
      for (const UndampedMode& m : modes.undamped_modes) {
        const double share = row >= 0 ? std::abs(m.shape[row]) : 0.0;
        if (share > best && m.frequency_hz > 0.0) {
          best = share;
          r.period = 1.0 / m.frequency_hz;
        }
      }
    }
    rep.blocks.push_back(r);
  }
  return rep;
}

}  // namespace railquake
