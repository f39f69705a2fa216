#include "railquake/track/deck_rails.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "railquake/structure/viaduct.h"

namespace railquake {

bool DeckRailOptions::IsValid(std::string* error) const {
  if (!(transition_length >= 0.0) || !std::isfinite(transition_length)) {
    if (error) *error = "transition_length = " + std::to_string(transition_length) + " must be >= 0 and finite";
    return false;
  }
  return true;
}

DeckRails::DeckRails(const Viaduct& viaduct, DeckRailOptions options)
    : viaduct_(viaduct), options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("deck rails: " + why);
  const Line& line = viaduct_.line();
  if (line.blocks.empty()) throw std::invalid_argument("deck rails: the viaduct has no blocks");
  for (const StructureBlock& b : line.blocks)
    if (!(options_.transition_length < b.length))
      throw std::invalid_argument("deck rails: transition_length = " + std::to_string(options_.transition_length) +
                                  " m must be shorter than every row (row '" + b.id + "' is " +
                                  std::to_string(b.length) + " m)");
}

double DeckRails::x_start() const { return viaduct_.line().x_start(); }
double DeckRails::x_end() const { return viaduct_.line().x_end(); }

void DeckRails::row_line(int row, std::vector<std::pair<DofId, std::array<double, 2>>>& out) const {
  // The row's deck line is linear in x: two interior points give it exactly.
  const StructureBlock& b = viaduct_.line().blocks.at(static_cast<std::size_t>(row));
  const double x1 = b.x_start + 0.25 * b.length, x2 = b.x_start + 0.75 * b.length;
  const DeckPoint p1 = viaduct_.deck_lateral(x1), p2 = viaduct_.deck_lateral(x2);
  out.clear();
  for (auto [d, c] : p1.terms) out.push_back({d, {c, 0.0}});
  for (const auto& term : p2.terms) {
    const DofId d = term.first;  // a plain variable: clang 14 cannot capture a structured binding
    const double c = term.second;
    auto it = std::find_if(out.begin(), out.end(), [d](const auto& e) { return e.first == d; });
    if (it == out.end()) {
      out.push_back({d, {0.0, c}});
    } else {
      it->second[1] = c;
    }
  }
  // out[k].second = {c(x1), c(x2)} -> {c0, c1} of c0 + c1 x.
  for (auto& e : out) {
    const double c1 = e.second[0], c2 = e.second[1];
    const double slope = (c2 - c1) / (x2 - x1);
    e.second = {c1 - slope * x1, slope};
  }
}

DeckRails::Piece DeckRails::piece_at(double x) const {
  const Line& line = viaduct_.line();
  const int row = line.block_at(x);
  if (row < 0) throw std::out_of_range("deck rails: x = " + std::to_string(x) + " is off the line");
  const double half = 0.5 * options_.transition_length;
  const int last = static_cast<int>(line.blocks.size()) - 1;
  int joint = -1;
  if (half > 0.0) {
    const StructureBlock& b = line.blocks[static_cast<std::size_t>(row)];
    if (row > 0 && x < b.x_start + half) joint = row - 1;
    else if (row < last && x >= b.x_end() - half) joint = row;
  }
  Piece p;
  std::vector<std::pair<DofId, std::array<double, 2>>> a, b;
  auto put = [&](DofId d) {
    for (int k = 0; k < p.count; ++k)
      if (p.dofs[static_cast<std::size_t>(k)] == d) return k;
    if (p.count == kMaxTerms) throw std::logic_error("deck rails: more than kMaxTerms DOFs in a piece");
    p.dofs[static_cast<std::size_t>(p.count)] = d;
    return p.count++;
  };
  if (joint < 0) {
    const StructureBlock& blk = line.blocks[static_cast<std::size_t>(row)];
    p.x_lo = (half > 0.0 && row > 0) ? blk.x_start + half : blk.x_start;
    // block_at gives the next row from its x_start on (consecutive rows may overlap by the
    // line's 1e-6 m contiguity tolerance).
    p.x_hi = row < last ? line.blocks[static_cast<std::size_t>(row + 1)].x_start : blk.x_end();
    if (half > 0.0 && row < last) p.x_hi = std::min(p.x_hi, blk.x_end() - half);
    p.id = 2 * row;
    row_line(row, a);
    for (auto& [d, c] : a) {
      const auto k = static_cast<std::size_t>(put(d));
      p.a0[k] = c[0];
      p.a1[k] = c[1];
    }
  } else {
    p.id = 2 * joint + 1;
    p.x_joint = line.blocks[static_cast<std::size_t>(joint + 1)].x_start;
    p.x_lo = line.blocks[static_cast<std::size_t>(joint)].x_end() - half;
    p.x_hi = p.x_joint + half;
    row_line(joint, a);
    row_line(joint + 1, b);
    for (auto& [d, c] : a) {
      const auto k = static_cast<std::size_t>(put(d));
      p.a0[k] = c[0];
      p.a1[k] = c[1];
    }
    for (auto& [d, c] : b) {
      const auto k = static_cast<std::size_t>(put(d));
      p.b0[k] = c[0];
      p.b1[k] = c[1];
    }
  }
  return p;
}

void DeckRails::shape(const Piece& p, double x, double* n, double* dn) const {
  if (p.id % 2 == 0) {
    for (int k = 0; k < p.count; ++k) {
      n[k] = p.a0[k] + p.a1[k] * x;
      dn[k] = p.a1[k];
    }
    return;
  }
  const double l = options_.transition_length;
  double xi = (x - p.x_joint + 0.5 * l) / l;
  double w = 0.0, dw = 0.0;
  if (xi <= 0.0) {
    w = 0.0;
  } else if (xi >= 1.0) {
    w = 1.0;
  } else {
    w = xi * xi * (3.0 - 2.0 * xi);
    dw = 6.0 * xi * (1.0 - xi) / l;
  }
  for (int k = 0; k < p.count; ++k) {
    const double ua = p.a0[k] + p.a1[k] * x, ub = p.b0[k] + p.b1[k] * x;
    n[k] = (1.0 - w) * ua + w * ub;
    dn[k] = (1.0 - w) * p.a1[k] + w * p.b1[k] + dw * (ub - ua);
  }
}

double DeckRails::displacement(const std::vector<double>& q, double x) const {
  const Piece p = piece_at(x);
  std::array<double, kMaxTerms> n{}, dn{};
  shape(p, x, n.data(), dn.data());
  double u = 0.0;
  for (int k = 0; k < p.count; ++k) u += n[k] * q.at(static_cast<std::size_t>(p.dofs[k]));
  return u;
}

double DeckRails::slope(const std::vector<double>& q, double x) const {
  const Piece p = piece_at(x);
  std::array<double, kMaxTerms> n{}, dn{};
  shape(p, x, n.data(), dn.data());
  double u = 0.0;
  for (int k = 0; k < p.count; ++k) u += dn[k] * q.at(static_cast<std::size_t>(p.dofs[k]));
  return u;
}

DeckFollower::DeckFollower(const DeckRails* rails, double x) : rails_(rails) {
  if (rails_) piece_ = rails_->piece_at(x);
}

void DeckFollower::ahead(int pieces, int heading, std::vector<DofId>& out) const {
  if (!rails_) return;
  DeckRails::Piece p = piece_;
  for (int k = 0; k < pieces; ++k) {
    // Pieces hold [x_lo, x_hi): the next one up holds x_hi, the next one down x_lo - ulp.
    const double x = heading > 0 ? p.x_hi : std::nextafter(p.x_lo, -std::numeric_limits<double>::infinity());
    DeckRails::Piece next;
    try {
      next = rails_->piece_at(x);
    } catch (const std::out_of_range&) {
      return;  // the end of the line
    }
    if (next.id == p.id) return;  // the line's last piece holds its own end
    p = next;
    out.insert(out.end(), p.dofs.begin(), p.dofs.begin() + p.count);
  }
}

bool DeckFollower::update(double x) {
  if (!rails_) return false;
  if (x >= piece_.x_lo && x < piece_.x_hi) return false;
  DeckRails::Piece p;
  try {
    p = rails_->piece_at(x);
  } catch (const std::out_of_range&) {
    return false;  // off the modelled line: keep extrapolating the last piece
  }
  if (p.id == piece_.id) return false;
  const bool changed = p.count != piece_.count ||
                       !std::equal(p.dofs.begin(), p.dofs.begin() + p.count, piece_.dofs.begin());
  piece_ = p;
  return changed;
}

}  // namespace railquake
