// Assembly does no heap allocation per call (numerics.md: index maps precomputed, no search,
// no allocation per step), in the manner of Drake's LimitMalloc: operator new is replaced
// in this test executable and counts while a guard is active.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "railquake/elements/gap_spring.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/track/beam_line.h"
#include "railquake/track/moving_load.h"
#include "railquake/structure/trilinear.h"
#include "railquake/structure/viaduct.h"
#include "railquake/track/deck_rails.h"
#include "structure_support.h"
#include "test_support.h"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
// The nothrow forms too (std::stable_sort's buffer uses them): a replaced delete must never
// free what the sanitizer's or the library's own new allocated.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace railquake {
namespace {

struct CountAllocations {
  CountAllocations() { g_allocations = 0; g_counting = true; }
  ~CountAllocations() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

TEST(Allocation, ResidualJacobianRootsAndAcceptAllocateNothing) {
  System s;
  BeamLine beam(s, "rail", 0.0, 0.625, 32, BeamSection{6.4e6, 60.8, 0.0, 1e-5}, {{0, 32}, {}});
  const DofId wheel = s.add_dof("wheel"), body = s.add_dof("body");
  s.add<PointMass>(wheel, 1000.0, 9.81);
  s.add<PointMass>(body, 8000.0, 9.81);
  s.add<SpringDamper>(EndPoint::at(body), EndPoint::at(wheel), 1.2e6, 4e4);
  s.add<GapSpring>(EndPoint::at(body), EndPoint::at(wheel), 0.01, 0.0, 1e8);
  s.add<MovingSpring>(beam, MovingLoadPath{1.0, 10.0, 8}, wheel, 1.3e9, 1e4);
  Assembler a(s);
  testing::State st(a);
  std::vector<double> F(st.y.size()), values(static_cast<std::size_t>(a.nnz())),
      g(static_cast<std::size_t>(a.num_roots()));
  a.residual(0.0, st.y, st.yp, F);  // warm-up
  long count = 0;
  {
    CountAllocations guard;
    for (int i = 0; i < 100; ++i) {
      const double t = 1e-3 * i;  // 1 m of travel, inside the window of 8 elements
      a.residual(t, st.y, st.yp, F);
      a.jacobian(t, st.y, st.yp, 1e4, values);
      a.roots(t, st.y, st.yp, g);
      a.accept_step(t, st.y, st.yp);
    }
    count = guard.count();
  }
  EXPECT_EQ(count, 0);
  EXPECT_EQ(a.pattern_rebuilds(), 0);
}

// A wheel on rails that follow the deck asks its DeckFollower for the piece at every
// accepted step; inside the piece that is a range check (before, piece_at built the rows'
// deck lines in vectors at every step: about 1.7 million allocations in a 5 s run of 8 cars).
TEST(Allocation, DeckFollowerInsideItsPieceAllocatesNothing) {
  System sys;
  Viaduct v(sys, testing::uniform_line(3, true), ViaductOptions{}, nullptr);
  DeckRails rails(v);
  DeckFollower f(&rails, 5.0);  // in RF0 [0, 24], its row piece 0 .. 22.3 m
  long count = 0;
  bool changed = false;
  {
    CountAllocations guard;
    for (int i = 0; i < 1000; ++i) changed = f.update(5.0 + 0.015 * i) || changed;  // to 20 m
    count = guard.count();
  }
  EXPECT_EQ(count, 0);
  EXPECT_FALSE(changed);
  EXPECT_TRUE(f.update(23.0));  // into the transition at the joint RF0 / AG1
}

TEST(Allocation, TheCounterWorks) {
  long count = 0;
  {
    CountAllocations guard;
    auto* p = new std::vector<double>(10);
    delete p;
    count = guard.count();
  }
  EXPECT_EQ(count, 2);
}

// The hysteresis law is evaluated inside every residual of a structure run.
TEST(Allocation, TrilinearTrialAllocatesNothing) {
  TrilinearHysteresis law(skeleton_from_block(500e3, 0.6, 0.7));
  const double dy = law.skeleton().yield_displacement();
  for (double d : {2 * dy, -1.5 * dy, 0.5 * dy, 1.8 * dy}) law.commit(d);
  double sum = 0.0;
  long count = 0;
  {
    CountAllocations guard;
    for (int i = 0; i < 100; ++i) sum += law.trial((-3.0 + 0.06 * i) * dy).force;
    count = guard.count();
  }
  EXPECT_EQ(count, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace railquake
