// A uniform line for the structure tests: n identical rigid frames (24 m, 11 m high, 500 t,
// kh, Teq), with 8 m, 120 t adjustment girders between them when `girders`.
#pragma once

#include <string>

#include "railquake/structure/line.h"

namespace railquake::testing {

inline Line uniform_line(int blocks, bool girders, double kh = 0.6, double teq = 0.7) {
  Line l;
  l.name = "uniform";
  double x = 0.0;
  for (int i = 0; i < blocks; ++i) {
    if (girders && i > 0) {
      StructureBlock g;
      g.id = "AG" + std::to_string(i);
      g.type = BlockType::adjustment_girder;
      g.x_start = x;
      g.length = 8.0;
      g.height = 11.0;
      g.mass = 120e3;
      l.blocks.push_back(g);
      x += 8.0;
    }
    StructureBlock b;
    b.id = "RF" + std::to_string(i);
    b.x_start = x;
    b.length = 24.0;
    b.height = 11.0;
    b.mass = 500e3;
    b.kh = kh;
    b.teq = teq;
    l.blocks.push_back(b);
    x += 24.0;
  }
  return l;
}

}  // namespace railquake::testing
