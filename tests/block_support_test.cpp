// Structure blocks on their hysteretic supports, and the viaduct built from a line:
// the support's Jacobian by finite differences; a linear block's period equals Teq and its
// free decay gives back the 5 % damping; a yielding block under a real record agrees between
// IDA and Newmark; uniform input on identical blocks equals one block; wave passage delays
// each block's response by its arrival time; the deck under a girder moves linearly between
// its neighbours; a section's extraction; each block's modal period beside its Teq.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "railquake/analysis/modal.h"
#include "railquake/elements/point_mass.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/io/record_reader.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/seismic/time_function.h"
#include "railquake/structure/block_support.h"
#include "railquake/structure/viaduct.h"
#include "railquake/system/assembler.h"
#include "railquake/system/jacobian_check.h"
#include "structure_support.h"
#include "test_support.h"

namespace railquake {
namespace {

using testing::Recorder;
using testing::State;

BlockSupportParameters block(double mass = 500e3, double kh = 0.6, double teq = 0.7,
                             SupportLaw law = SupportLaw::trilinear) {
  BlockSupportParameters p;
  p.mass = mass;
  p.yaw_inertia = mass * (24.0 * 24.0 + 11.6 * 11.6) / 12.0;
  p.skeleton = skeleton_from_block(mass, kh, teq);
  p.law = law;
  p.yaw_radius = std::sqrt(80.0);
  return p;
}

GroundMotion kobe(double pga_g) {
  const GroundMotion g = read_record(std::string(RAILQUAKE_SOURCE_DIR) + "/tests/data/records/kobe_jma_1995_ns_rsn1106.AT2");
  return baseline_correct(scale_to_pga(g, pga_g * kStandardGravity));
}

TEST(BlockSupport, JacobianMatchesFiniteDifferencesOnEveryBranch) {
  const auto ground = make_harmonic(0.01, 1.0);
  BlockSupport s(0, 1, block(), ground);
  const double dy = s.parameters().skeleton.yield_displacement();
  // Relative displacements in the elastic, cracked and yielded ranges, both signs (away
  // from the kinks, where the one-sided slopes differ).
  for (double d : {0.003, -0.02, 0.05, -0.09, 0.2}) {
    SCOPED_TRACE(d);
    const double t = 0.3;
    Eigen::VectorXd y(4), yp(4);
    y << d + ground->value(t), 0.4 * d / dy / std::sqrt(80.0), 0.7, -0.2;
    yp << 0.7, -0.2, 3.0, 1.0;
    const JacobianCheckResult r = check_component_jacobian(s, t, y, yp, 50.0);
    EXPECT_TRUE(r.ok) << r.report();
  }
}

// A linear block (secant stiffness at yield) released from 10 mm: the period of its free
// vibration is Teq / sqrt(1 - zeta^2) (damped), and the log decrement of successive peaks
// gives zeta. IDA at rtol 1e-9 on a 1 ms grid: peaks and zero crossings are interpolated
// (quadratic through 3 samples: error ~1e-7 of the period); tolerances 1e-4 (period) and
// 5e-4 (zeta, absolute) cover that with a margin.
TEST(BlockSupport, LinearBlockHasPeriodTeqAndFivePercentDamping) {
  const double teq = 0.7, zeta = 0.05;
  System sys;
  const DofId y = sys.add_dof("y", 0.01);
  BlockSupportParameters p = block(500e3, 0.6, teq, SupportLaw::linear);
  p.yaw_radius = 0.0;
  p.damping_ratio = zeta;
  sys.add<PointMass>(y, p.mass);
  sys.add<BlockSupport>(y, -1, p, nullptr);
  Assembler a(sys);
  State s(a);
  Recorder rec({a.q_index(y)});
  IdaOptions o;
  o.t_end = 5.0 * teq;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  o.max_order = 5;
  const RunSummary r = IdaIntegrator(o).run(a, s.y, s.yp, &rec);
  ASSERT_TRUE(r.ok()) << r.report();
  std::vector<double> peak_t, peak_u;
  for (std::size_t i = 1; i + 1 < rec.times.size(); ++i) {
    const double u0 = rec.values[i - 1][0], u1 = rec.values[i][0], u2 = rec.values[i + 1][0];
    if (u1 > u0 && u1 >= u2 && u1 > 0.0) {
      const double h = rec.times[i] - rec.times[i - 1], den = u0 - 2 * u1 + u2;
      const double s_off = 0.5 * (u0 - u2) / den;
      peak_t.push_back(rec.times[i] + s_off * h);
      peak_u.push_back(u1 - 0.25 * (u0 - u2) * s_off);
    }
  }
  ASSERT_GE(peak_t.size(), 3u);
  const double period = (peak_t.back() - peak_t.front()) / static_cast<double>(peak_t.size() - 1);
  EXPECT_NEAR(period / (teq / std::sqrt(1 - zeta * zeta)), 1.0, 1e-4);
  const double delta = std::log(peak_u[0] / peak_u[1]);
  EXPECT_NEAR(delta / std::sqrt(4 * std::numbers::pi * std::numbers::pi + delta * delta), zeta, 5e-4);
}

struct BlockRun {
  RunSummary summary;
  double peak = 0.0, residual = 0.0, ductility = 0.0;
};

BlockRun yielding_block(const GroundMotion& g, bool newmark) {
  System sys;
  const DofId y = sys.add_dof("y");
  BlockSupportParameters p = block();
  p.yaw_radius = 0.0;
  sys.add<PointMass>(y, p.mass);
  BlockSupport& support = sys.add<BlockSupport>(y, -1, p, make_motion_function(g, MotionQuantity::displacement));
  Assembler a(sys);
  State s(a);
  Recorder rec({a.q_index(y)});
  BlockRun out;
  if (newmark) {
    NewmarkOptions o;
    o.t_end = g.duration();
    o.step = 1e-3;
    o.output_interval = 1e-3;
    out.summary = NewmarkIntegrator(o).run(a, s.y, s.yp, &rec);
  } else {
    IdaOptions o;
    o.t_end = g.duration();
    o.rtol = 1e-6;
    o.atol = 1e-9;
    o.output_interval = 1e-3;
    out.summary = IdaIntegrator(o).run(a, s.y, s.yp, &rec);
  }
  out.peak = support.max_relative_displacement();
  out.residual = support.lateral_law().displacement();
  out.ductility = support.lateral_law().ductility();
  return out;
}

// Kobe JMA NS at 0.8 g on a block of kh 0.6, Teq 0.7 s: it yields (ductility 3.2). IDA
// (rtol 1e-6) and Newmark average acceleration (h = 1 ms) agree: peak 236.96 vs 236.95 mm
// (3e-5), residual 46.07 vs 46.10 mm (1.4e-4 of the peak); bounds 1e-3 and 1e-3 of the peak,
// because the hysteresis turns at each integrator's own accepted steps.
TEST(BlockSupport, YieldingBlockUnderARecordIdaAndNewmarkAgree) {
  const GroundMotion g = kobe(0.8);
  const BlockRun ida = yielding_block(g, false), nm = yielding_block(g, true);
  ASSERT_TRUE(ida.summary.ok()) << ida.summary.report();
  ASSERT_TRUE(nm.summary.ok()) << nm.summary.report();
  RecordProperty("ida_peak_m", std::to_string(ida.peak));
  RecordProperty("newmark_peak_m", std::to_string(nm.peak));
  RecordProperty("ida_residual_m", std::to_string(ida.residual));
  RecordProperty("newmark_residual_m", std::to_string(nm.residual));
  RecordProperty("ductility", std::to_string(ida.ductility));
  EXPECT_GT(ida.ductility, 1.0);  // it did yield
  EXPECT_NEAR(ida.peak / nm.peak, 1.0, 1e-3);
  EXPECT_NEAR(ida.residual, nm.residual, 1e-3 * ida.peak);
}

using testing::uniform_line;

struct LineRun {
  RunSummary summary;
  std::vector<double> times;
  std::vector<std::vector<double>> y;  // per output, per block
};

LineRun run_line(const Line& line, const ViaductOptions& o, const GroundMotion& g, double t_end) {
  System sys;
  Viaduct v(sys, line, o, &g);
  Assembler a(sys);
  std::vector<Assembler::Index> idx;
  for (int i = 0; i < v.num_blocks(); ++i)
    if (v.has_dofs(i)) idx.push_back(a.q_index(v.lateral_dof(i)));
  State s(a);
  Recorder rec(idx);
  IdaOptions io;
  io.t_end = t_end;
  io.rtol = 1e-8;
  io.atol = 1e-11;
  io.output_interval = 0.005;
  LineRun out;
  out.summary = IdaIntegrator(io).run(a, s.y, s.yp, &rec);
  out.times = rec.times;
  out.y = rec.values;
  return out;
}

// Identical blocks without girders under the same input are identical single blocks:
// each block's history equals the single block's. Not bit for bit: the hysteresis turns at
// accepted steps, and the two runs' steps differ (the 3-block run also carries the yaw DOFs
// in its error norm); measured 1.1e-6 of the peak at rtol 1e-8, bound 1e-5.
TEST(Viaduct, UniformInputOnIdenticalBlocksEqualsOneBlock) {
  const GroundMotion g = kobe(0.6);
  ViaductOptions o;
  o.wave.direction = WaveDirection::none;
  const LineRun three = run_line(uniform_line(3, false), o, g, 12.0);
  const LineRun one = run_line(uniform_line(1, false), o, g, 12.0);
  ASSERT_TRUE(three.summary.ok() && one.summary.ok());
  ASSERT_EQ(three.times.size(), one.times.size());
  double peak = 0.0;
  for (const auto& row : one.y) peak = std::max(peak, std::abs(row[0]));
  for (std::size_t k = 0; k < one.times.size(); ++k)
    for (int b = 0; b < 3; ++b) ASSERT_NEAR(three.y[k][b], one.y[k][0], 1e-5 * peak) << k << " " << b;
}

// Wave passage (with the train, Vs 400 m/s, 30 deg): identical blocks 24 m apart are hit
// 24 * 0.5 / 400 = 0.03 s after each other, and their responses (absolute displacement) are
// the first block's shifted by that (a multiple of the 5 ms output grid); same tolerance
// and reason (measured 1.1e-6 of the peak).
TEST(Viaduct, WavePassageDelaysEachBlockByItsArrivalTime) {
  const GroundMotion g = kobe(0.6);
  ViaductOptions o;
  o.wave.direction = WaveDirection::with_train;
  const LineRun r = run_line(uniform_line(3, false), o, g, 12.0);
  ASSERT_TRUE(r.summary.ok());
  double peak = 0.0;
  for (const auto& row : r.y) peak = std::max(peak, std::abs(row[0]));
  const int shift = 6;  // 0.03 s / 0.005 s
  for (std::size_t k = 0; k + 2 * shift < r.times.size(); ++k) {
    ASSERT_NEAR(r.y[k + shift][1], r.y[k][0], 1e-5 * peak) << k;
    ASSERT_NEAR(r.y[k + 2 * shift][2], r.y[k][0], 1e-5 * peak) << k;
  }
  // Against the train: the last block first.
  o.wave.direction = WaveDirection::against_train;
  const LineRun back = run_line(uniform_line(3, false), o, g, 12.0);
  for (std::size_t k = 0; k + 2 * shift < back.times.size(); ++k)
    ASSERT_NEAR(back.y[k + 2 * shift][0], back.y[k][2], 1e-5 * peak) << k;
}

TEST(Viaduct, GirderDeckMovesLinearlyBetweenItsNeighboursAndCarriesHalfItsMass) {
  System sys;
  const Line l = uniform_line(2, true);  // RF0 [0, 24], AG1 [24, 32], RF1 [32, 56]
  Viaduct v(sys, l, ViaductOptions{}, nullptr);
  EXPECT_FALSE(v.has_dofs(1));
  EXPECT_DOUBLE_EQ(v.mass(0), 500e3 + 60e3);
  EXPECT_DOUBLE_EQ(v.mass(2), 500e3 + 60e3);
  std::vector<double> q(static_cast<std::size_t>(sys.num_dofs()), 0.0);
  q[v.lateral_dof(0)] = 0.01;
  q[v.yaw_dof(0)] = 1e-4;    // right end of RF0: 0.01 + 12e-4
  q[v.lateral_dof(2)] = -0.02;
  q[v.yaw_dof(2)] = -2e-4;   // left end of RF1: -0.02 + 24e-4... (x - 44) = -12 -> -0.02 + 0.0024
  const double left = 0.01 + 12.0 * 1e-4, right = -0.02 + (-12.0) * (-2e-4);
  EXPECT_NEAR(v.deck_lateral(q, 24.0), left, 1e-15);
  EXPECT_NEAR(v.deck_lateral(q, 32.0 - 1e-12), right, 1e-12);
  EXPECT_NEAR(v.deck_lateral(q, 26.0), left + 0.25 * (right - left), 1e-15);
  // Joint angles: RF0 | AG1 and AG1 | RF1 (the girder's yaw is its end difference / 8 m).
  const double girder_yaw = (right - left) / 8.0;
  EXPECT_NEAR(v.joint_angle(q, 0), girder_yaw - 1e-4, 1e-15);
  EXPECT_NEAR(v.joint_angle(q, 1), -2e-4 - girder_yaw, 1e-15);
}

// Each block's lateral period from the modal analysis of the whole (linear) section beside
// its Teq: with the linear (secant) law the blocks are independent oscillators of period Teq
// exactly (the skeleton is built on the block's mass with its girder shares), so the
// eigenvalues reproduce Teq to round-off (1e-9).
TEST(Viaduct, ModalPeriodsOfALinearSectionAreTheBlocksTeq) {
  Line l = uniform_line(3, true);
  l.blocks[2].teq = 0.9;  // the middle block
  System sys;
  ViaductOptions o;
  o.law = SupportLaw::linear;
  Viaduct v(sys, l, o, nullptr);
  Assembler a(sys);
  State s(a);
  ModalOptions mo;
  mo.compute_undamped = true;
  const ModalResult m = modal_analysis(a, 0.0, s.y, s.yp, mo);
  ASSERT_TRUE(m.ok()) << m.message;
  std::vector<double> periods;
  for (const auto& u : m.undamped_modes) periods.push_back(1.0 / u.frequency_hz);
  // Lateral modes: Teq 0.7 (two blocks) and 0.9; yaw modes are other numbers.
  int found_07 = 0, found_09 = 0;
  for (double T : periods) {
    if (std::abs(T - 0.7) < 1e-9) ++found_07;
    if (std::abs(T - 0.9) < 1e-9) ++found_09;
  }
  EXPECT_EQ(found_07, 2);
  EXPECT_EQ(found_09, 1);
}

TEST(Viaduct, ExtractionKeepsWholeBlocksAndAddsAveragedRuns) {
  const Line l = uniform_line(10, true);  // 10 blocks, 9 girders: 312 m
  const Line s = extract_section(l, 100.0, 180.0);
  ASSERT_GE(s.blocks.size(), 3u);
  EXPECT_EQ(s.blocks.front().type, BlockType::pre_run);
  EXPECT_EQ(s.blocks.back().type, BlockType::post_run);
  EXPECT_NE(s.blocks[1].type, BlockType::adjustment_girder);
  EXPECT_NE(s.blocks[s.blocks.size() - 2].type, BlockType::adjustment_girder);
  EXPECT_LE(s.blocks[1].x_start, 100.0);
  EXPECT_GE(s.blocks[s.blocks.size() - 2].x_end(), 180.0);
  EXPECT_DOUBLE_EQ(s.blocks.front().x_end(), s.blocks[1].x_start);  // contiguous
  EXPECT_DOUBLE_EQ(s.blocks.front().kh, 0.6);                       // the average of equals
  EXPECT_DOUBLE_EQ(s.blocks.front().mass, 500e3 / 24.0 * 200.0);   // mass per metre x 200 m
  EXPECT_FALSE(check_line(s).has_value());
}

}  // namespace
}  // namespace railquake
