// A straight line of equal beam elements from x_start: creates the node DOFs
// ("<name>.w<i>", "<name>.r<i>") and the elements in a System, and answers where a
// point x lies (element, local coordinate) for moving loads.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "railquake/system/system.h"
#include "railquake/track/beam_element.h"

namespace railquake {

struct BeamSupports {
  std::vector<int> pinned_nodes;   // deflection held at zero
  std::vector<int> clamped_nodes;  // deflection and rotation held at zero
};

class BeamLine {
 public:
  BeamLine(System& system, std::string name, double x_start, double element_length,
           int num_elements, const BeamSection& section, const BeamSupports& supports);

  int num_elements() const { return num_elements_; }
  int num_nodes() const { return num_elements_ + 1; }
  double x_start() const { return x_start_; }
  double x_end() const { return x_start_ + element_length_ * num_elements_; }
  double element_length() const { return element_length_; }
  // DOF of node i: deflection and rotation (-1 where held).
  DofId deflection_dof(int node) const { return w_.at(node); }
  DofId rotation_dof(int node) const { return r_.at(node); }
  std::array<DofId, 4> element_dofs(int e) const;
  // Element containing x (at an interior node, the element that starts there; at x_end the
  // last one), or -1 when x is off the beam.
  int element_at(double x) const;
  double local_coordinate(int e, double x) const;

 private:
  std::string name_;
  double x_start_, element_length_;
  int num_elements_;
  std::vector<DofId> w_, r_;
};

}  // namespace railquake
