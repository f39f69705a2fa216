// Test model shared by tests/error_test_scope_test.cpp and tests/run_leaders_test.cpp: a
// 1 Hz oscillator released from 10 mm (closed form in the scope test) and, uncoupled from
// it, a 400 Hz one driven at 300 Hz. Resolving the fast one to rtol takes steps of a
// fraction of its 3.3 ms period; the slow one alone far fewer.
#pragma once

#include <cmath>
#include <numbers>

#include "railquake/elements/external_force.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/system/system.h"

namespace railquake::testing {

struct TwoOscillators {
  System s;
  DofId slow = -1, fast = -1;
  explicit TwoOscillators(bool with_fast) {
    constexpr double pi = std::numbers::pi;
    slow = s.add_dof("slow", 0.01);
    s.add<PointMass>(slow, 1.0, 0.0);
    s.add<SpringDamper>(EndPoint::at(slow), EndPoint::fixed(), std::pow(2.0 * pi, 2), 2.0 * 0.02 * 2.0 * pi);
    if (!with_fast) return;
    fast = s.add_dof("fast");
    s.add<PointMass>(fast, 1.0, 0.0);
    s.add<SpringDamper>(EndPoint::at(fast), EndPoint::fixed(), std::pow(2.0 * pi * 400.0, 2), 2.0 * 0.02 * 2.0 * pi * 400.0);
    s.add<ExternalForce>(fast, make_harmonic(1e3, 300.0));
  }
};

}  // namespace railquake::testing
