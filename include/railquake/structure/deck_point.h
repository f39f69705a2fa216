// Where a rail meets the structure: the deck's displacement in one direction at one point,
// sum_j c_j q_j over structure DOFs (empty: the fixed ground). The structure says what it is
// at any x (Viaduct::deck_lateral); the track's fasteners and foundations hang on it.
#pragma once

#include <utility>
#include <vector>

#include "railquake/system/component.h"

namespace railquake {

struct DeckPoint {
  std::vector<std::pair<DofId, double>> terms;
};

}  // namespace railquake
