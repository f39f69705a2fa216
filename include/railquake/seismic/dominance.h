// Dominance time of a ground motion: the time with the strongest power to cause
// derailment. Definition (railquake's, stated): the acceleration is band-passed (zero-phase
// Butterworth, motion_processing.h) to the band of the vehicle's rolling and of the shake
// table's most dangerous frequencies, and the dominance time is the centre of the window
// of the given length over which the energy integral of a_bp^2 is largest.
// Defaults: band 0.4-2.5 Hz (the car's lower- and upper-centre rolling modes are 0.53 and
// 0.92 Hz; the shake-table limit is lowest at 1.25-2.25 Hz), window 4 s (several cycles of
// the rolling modes).
#pragma once

#include <string>

#include "railquake/seismic/ground_motion.h"

namespace railquake {

struct DominanceOptions {
  double low_hz = 0.4;
  double high_hz = 2.5;
  int order = 4;
  double window = 4.0;  // s, > 0 and <= the record's duration
  bool IsValid(std::string* error) const;
};

struct DominanceResult {
  double time = 0.0;          // s, centre of the strongest window
  double window_start = 0.0;  // s
  double window_end = 0.0;    // s
  double energy_share = 0.0;  // that window's share of the whole band-passed energy, (0, 1]
};

DominanceResult dominance_time(const GroundMotion& motion, const DominanceOptions& options = {});

}  // namespace railquake
