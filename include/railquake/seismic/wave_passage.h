// Wave passage along the line (model.md section 6, paper Eq. 8): a wave arriving from the
// seismic bedrock at incidence angle phi sweeps the line with apparent speed Vs / sin(phi),
// so a block at distance x from the first arrives dt = x sin(phi) / Vs later. With Vs = 400
// m/s and phi = 30 deg, blocks 32 m apart (24 m viaduct + 8 m girder) differ by 0.04 s.
// Direction: with_train = the wave travels in the train's direction (+x; the block at the
// smallest x is hit first); against_train = the opposite (the block at the largest x first).
// none = every block at once.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace railquake {

class TimeFunction;

enum class WaveDirection { none, with_train, against_train };
const char* to_string(WaveDirection d);  // "none", "with_train", "against_train"

struct WavePassage {
  double vs = 400.0;            // m/s, shear wave speed at the seismic bedrock surface, > 0
  double incidence_deg = 30.0;  // in [0, 90]
  WaveDirection direction = WaveDirection::with_train;
  bool IsValid(std::string* error) const;
  // Delay per unit length along the line, sin(phi) / Vs (s/m).
  double slowness() const;
};

// Arrival delay of each block (x = the block's reference position along the line, e.g. its
// centre of gravity; any order), >= 0, the first-hit block at 0.
std::vector<double> arrival_delays(const std::vector<double>& block_x, const WavePassage& w);

// f(t - delay): the delayed input of one block (value and rate both shifted).
std::shared_ptr<const TimeFunction> make_delayed(std::shared_ptr<const TimeFunction> f,
                                                 double delay);

}  // namespace railquake
