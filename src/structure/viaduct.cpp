#include "railquake/structure/viaduct.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "railquake/elements/point_mass.h"
#include "railquake/seismic/time_function.h"

namespace railquake {

bool ViaductOptions::IsValid(std::string* error) const {
  std::ostringstream s;
  std::string why;
  if (!(unloading_exponent >= 0.0 && unloading_exponent <= 1.0)) s << "unloading_exponent must be in [0, 1], got " << unloading_exponent;
  else if (!(ultimate_ductility > 1.0)) s << "ultimate_ductility must be > 1, got " << ultimate_ductility;
  else if (!(deck_width > 0.0) || !std::isfinite(deck_width)) s << "deck_width must be > 0, got " << deck_width;
  else if (!wave.IsValid(&why)) s << "wave: " << why;
  if (error) *error = s.str();
  return s.str().empty();
}

namespace {

double yaw_radius(const StructureBlock& b) {
  switch (b.type) {
    case BlockType::rigid_frame: return std::sqrt(80.0);  // rows at +-4, +-12 m: mean x^2 = 80
    case BlockType::over_bridge: return 15.0;
    case BlockType::river_bridge: return 0.5 * b.length;
    default: return 0.0;
  }
}

}  // namespace

Viaduct::Viaduct(System& system, const Line& line, const ViaductOptions& options,
                 const GroundMotion* ground)
    : line_(line), options_(options) {
  if (std::string e; !options.IsValid(&e)) throw std::invalid_argument("viaduct: " + e);
  if (line_.blocks.empty()) throw std::invalid_argument("viaduct: the line has no blocks");
  const int n = num_blocks();
  lateral_.assign(n, -1);
  yaw_.assign(n, -1);
  supports_.assign(n, nullptr);
  delays_.assign(n, 0.0);
  masses_.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const StructureBlock& b = line_.blocks[i];
    if (b.type == BlockType::adjustment_girder) {
      if (i == 0 || i == n - 1 || line_.blocks[i - 1].type == BlockType::adjustment_girder ||
          line_.blocks[i + 1].type == BlockType::adjustment_girder)
        throw std::invalid_argument("viaduct: adjustment girder '" + b.id + "' needs a block with DOFs on each side");
      masses_[i - 1] += 0.5 * b.mass;
      masses_[i + 1] += 0.5 * b.mass;
    } else {
      masses_[i] += b.mass;
    }
  }
  std::vector<double> centres;
  std::vector<int> rows;
  for (int i = 0; i < n; ++i) {
    if (line_.blocks[i].type == BlockType::adjustment_girder) continue;
    centres.push_back(line_.blocks[i].x_centre());
    rows.push_back(i);
  }
  const std::vector<double> delays = arrival_delays(centres, options_.wave);
  for (std::size_t k = 0; k < rows.size(); ++k) delays_[rows[k]] = delays[k];

  std::shared_ptr<const TimeFunction> displacement;
  if (ground) displacement = make_motion_function(*ground, MotionQuantity::displacement);
  for (int i : rows) {
    const StructureBlock& b = line_.blocks[i];
    const double r = options_.yaw ? yaw_radius(b) : 0.0;
    lateral_[i] = system.add_dof(b.id + ".y");
    if (r > 0.0) yaw_[i] = system.add_dof(b.id + ".yaw");
    BlockSupportParameters p;
    p.mass = masses_[i];
    p.yaw_inertia = masses_[i] * (b.length * b.length + options_.deck_width * options_.deck_width) / 12.0;
    SkeletonRatios ratios;
    ratios.crack_ratio = b.crack_ratio;
    ratios.yield_secant_ratio = b.yield_secant_ratio;
    ratios.post_yield_ratio = b.post_yield_ratio;
    ratios.ultimate_ductility = options_.ultimate_ductility;
    // The skeleton from the block's own mass (kh m g, Teq): the girder shares ride on it.
    p.skeleton = skeleton_from_block(masses_[i], b.kh, b.teq, ratios);
    p.law = options_.law;
    p.unloading_exponent = options_.unloading_exponent;
    p.yaw_radius = r;
    p.damping_ratio = b.damping;
    std::shared_ptr<const TimeFunction> g;
    if (displacement) g = delays_[i] == 0.0 ? displacement : make_delayed(displacement, delays_[i]);
    system.add<PointMass>(lateral_[i], p.mass).set_name(b.id + ".mass");
    if (r > 0.0) system.add<PointMass>(yaw_[i], p.yaw_inertia).set_name(b.id + ".yaw_inertia");
    BlockSupport& support = system.add<BlockSupport>(lateral_[i], yaw_[i], p, g);
    support.set_name(b.id + ".support");
    supports_[i] = &support;
  }
}

DeckPoint Viaduct::block_point(int i, double x) const {
  DeckPoint p;
  p.terms.push_back({lateral_[i], 1.0});
  if (yaw_[i] >= 0) p.terms.push_back({yaw_[i], x - line_.blocks[i].x_centre()});
  return p;
}

DeckPoint Viaduct::deck_lateral(double x) const {
  int i = line_.block_at(x);
  if (i < 0) throw std::invalid_argument("viaduct: x = " + std::to_string(x) + " is off the line");
  const StructureBlock& b = line_.blocks[i];
  if (b.type != BlockType::adjustment_girder) return block_point(i, x);
  // Simply supported: linear between the left block's right end and the right block's left end.
  const double s = (x - b.x_start) / b.length;
  DeckPoint left = block_point(i - 1, b.x_start), right = block_point(i + 1, b.x_end());
  DeckPoint p;
  for (auto [d, c] : left.terms) p.terms.push_back({d, (1.0 - s) * c});
  for (auto [d, c] : right.terms) p.terms.push_back({d, s * c});
  return p;
}

double Viaduct::deck_lateral(const std::vector<double>& q, double x) const {
  double u = 0.0;
  for (auto [d, c] : deck_lateral(x).terms) u += c * q.at(static_cast<std::size_t>(d));
  return u;
}

double Viaduct::row_yaw(const std::vector<double>& q, int i) const {
  const StructureBlock& b = line_.blocks[i];
  if (b.type == BlockType::adjustment_girder)
    return (deck_lateral(q, b.x_end()) - deck_lateral(q, b.x_start)) / b.length;
  return yaw_[i] >= 0 ? q.at(static_cast<std::size_t>(yaw_[i])) : 0.0;
}

double Viaduct::joint_angle(const std::vector<double>& q, int joint) const {
  return row_yaw(q, joint + 1) - row_yaw(q, joint);
}

Line extract_section(const Line& line, double x_a, double x_b, double run_length) {
  if (!(x_b > x_a)) throw std::invalid_argument("extract_section: needs x_b > x_a");
  if (!(run_length > 0.0)) throw std::invalid_argument("extract_section: run_length must be > 0");
  const int n = static_cast<int>(line.blocks.size());
  int first = -1, last = -1;
  for (int i = 0; i < n; ++i) {
    const StructureBlock& b = line.blocks[i];
    if (b.type == BlockType::pre_run || b.type == BlockType::post_run) continue;
    if (b.x_end() > x_a && b.x_start < x_b) {
      if (first < 0) first = i;
      last = i;
    }
  }
  if (first < 0) throw std::invalid_argument("extract_section: no structure in [" + std::to_string(x_a) + ", " + std::to_string(x_b) + "]");
  // Never start or end on a girder: widen onto the neighbouring structure, or (next to the
  // line's own pre- or post-run, which the extraction replaces) narrow past the girder.
  auto is_run = [&](int i) {
    return line.blocks[i].type == BlockType::pre_run || line.blocks[i].type == BlockType::post_run;
  };
  while (line.blocks[first].type == BlockType::adjustment_girder)
    first = first > 0 && !is_run(first - 1) ? first - 1 : first + 1;
  while (line.blocks[last].type == BlockType::adjustment_girder)
    last = last < n - 1 && !is_run(last + 1) ? last + 1 : last - 1;
  if (first > last) throw std::invalid_argument("extract_section: no block with DOFs in the section");
  auto average = [&](int from, int to, int step, BlockType type, double x_start) {
    // The rigid frames met walking from `from` by `step` within run_length of the section.
    StructureBlock avg;
    avg.type = type;
    avg.id = type == BlockType::pre_run ? "PRE" : "POST";
    avg.x_start = x_start;
    avg.length = run_length;
    double height = 0, mass_per_m = 0, kh = 0, teq = 0, cr = 0, ys = 0, py = 0, damping = 0;
    int count = 0;
    const double edge = type == BlockType::pre_run ? line.blocks[first].x_start : line.blocks[last].x_end();
    for (int i = from; i >= 0 && i < n && i != to; i += step) {
      const StructureBlock& b = line.blocks[i];
      if (std::abs(b.x_centre() - edge) > run_length) break;
      if (b.type != BlockType::rigid_frame) continue;
      height += b.height; mass_per_m += b.mass / b.length; kh += b.kh; teq += b.teq;
      cr += b.crack_ratio; ys += b.yield_secant_ratio; py += b.post_yield_ratio; damping += b.damping;
      ++count;
    }
    if (count == 0) {  // none outside: the section's own rigid frames
      for (int i = first; i <= last; ++i) {
        const StructureBlock& b = line.blocks[i];
        if (b.type != BlockType::rigid_frame) continue;
        height += b.height; mass_per_m += b.mass / b.length; kh += b.kh; teq += b.teq;
        cr += b.crack_ratio; ys += b.yield_secant_ratio; py += b.post_yield_ratio; damping += b.damping;
        ++count;
      }
    }
    if (count == 0) throw std::invalid_argument("extract_section: no rigid frame to average for the " + avg.id);
    avg.height = height / count; avg.mass = mass_per_m / count * run_length; avg.kh = kh / count; avg.teq = teq / count;
    avg.crack_ratio = cr / count; avg.yield_secant_ratio = ys / count; avg.post_yield_ratio = py / count; avg.damping = damping / count;
    return avg;
  };
  Line out;
  out.name = line.name + " [" + std::to_string(x_a) + ", " + std::to_string(x_b) + "]";
  out.blocks.push_back(average(first - 1, -1, -1, BlockType::pre_run, line.blocks[first].x_start - run_length));
  for (int i = first; i <= last; ++i) out.blocks.push_back(line.blocks[i]);
  out.blocks.push_back(average(last + 1, n, +1, BlockType::post_run, line.blocks[last].x_end()));
  return out;
}

}  // namespace railquake
