# railquake verification model: the default model shipped with railquake.
#
# Two independent parts in one system, eablic source, [D] derived by computation, [E] engineering estimate (no source).
#
, Part 1 is a beam test, not a realistic track: a bare rail over 20 m with no fasteners is
# very flexible (static midspanove is already static equilibrium

outputs:
  dofseflection
  interval: 1.0e-3
