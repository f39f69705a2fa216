// A two-row line on the deck for the contact tests: RF0 [0, 24], AG1 [24, 32], RF1 [32, 56]
// (testing::uniform_line(2, true)), its viaduct and the deck rails on it.
#pragma once

#include <memory>

#include "railquake/structure/viaduct.h"
#include "railquake/system/system.h"
#include "railquake/track/deck_rails.h"
#include "structure_support.h"

namespace railquake::testing {

struct DeckFixture {
  System system;
  Line line = uniform_line(2, true);
  std::unique_ptr<Viaduct> viaduct;
  std::unique_ptr<DeckRails> deck;
  DeckFixture() {
    viaduct = std::make_unique<Viaduct>(system, line, ViaductOptions{}, nullptr);
    deck = std::make_unique<DeckRails>(*viaduct);
  }
};

}  // namespace railquake::testing
