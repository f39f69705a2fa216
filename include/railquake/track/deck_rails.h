// The cheaper rail model that model.md section 4 allows: "the rail follows the deck". The
// rails' lateral position at x is the deck's lateral displacement there (Viaduct's
// DeckPoint: the block's y + (x - x_cg) yaw, linear along an adjustment girder), i.e. a
// linear combination of structure DOFs with coefficients n_k(x); vertically the rails are
// rigid (the structure model has no vertical DOFs; irregularities stay in the prescribed
// RailInput).
//
// What a continuous rail does at a joint, the deck does not: the deck's lateral displacement
// jumps (two blocks' ends) or kinks (a girder) there, while the rail, a beam on the
// fasteners, bends smoothly over its own characteristic length. Here the deck lines of the
// two rows at a joint x_j are blended over a transition of length l centred on x_j:
//   u(x) = (1 - w) u_left(x) + w u_right(x),  w = 3 xi^2 - 2 xi^3,  xi = (x - x_j + l/2) / l,
// where u_left, u_right are the rows' deck lines (linear in x, extended past their row's
// end). u is C1 along the line, and linear in the structure DOFs with
//   n_k(x) = (1 - w) a_k(x) + w b_k(x),  dn_k/dx = (1 - w) a_k' + w b_k' + w' (b_k - a_k).
// Default l = 2 pi / beta = 3.4 m [D], with beta = (k / (4 EI))^(1/4) = 1.84 1/m for JIS 60
// (EI lateral 1.05 MN m^2) on 30 MN/m fasteners every 0.625 m (rail_track.h): the length over
// which a beam on an elastic foundation spreads a kink imposed at its support. How far this
// is from the beam model on a coupled run is measured in tests/coupled_run_test.cpp.
//
// A moving point uses a Piece (the row, or the transition, holding x; its structure DOFs)
// chosen on accepted steps only, and shape(piece, x) also slightly outside it (a row's
// line extended, xi clamped to [0, 1] in a transition: continuous).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "railquake/system/component.h"

namespace railquake {

class Viaduct;

struct DeckRailOptions {
  double transition_length = 3.4;  // l [m] [D] (see above); 0 = no smoothing (kinks, jumps)
  // false with a message when l < 0, not finite, or not shorter than every row with DOFs
  // or girder (two transitions must not overlap).
  bool IsValid(std::string* error) const;
};

class DeckRails {
 public:
  static constexpr int kMaxTerms = 8;
  struct Piece {
    int id = -1;  // 2 * row (a row), 2 * joint + 1 (the transition at joint `joint`)
    int count = 0;
    std::array<DofId, kMaxTerms> dofs{};
    // The rows' deck lines: coefficient of dofs[k] in row a (left) and b (right) is
    // a0[k] + a1[k] x, b0[k] + b1[k] x (b unused for a row piece).
    std::array<double, kMaxTerms> a0{}, a1{}, b0{}, b1{};
    double x_joint = 0.0;
    // The x range in which piece_at returns this piece: [x_lo, x_hi).
    double x_lo = 0.0, x_hi = 0.0;
  };

  // The viaduct must outlive this. std::invalid_argument for invalid options (also when the
  // transition is not shorter than some row of the viaduct's line).
  DeckRails(const Viaduct& viaduct, DeckRailOptions options = {});
  const DeckRailOptions& options() const { return options_; }
  const Viaduct& viaduct() const { return viaduct_; }
  double x_start() const;
  double x_end() const;

  // The piece holding x; std::out_of_range off the line.
  Piece piece_at(double x) const;
  // n_k(x) and dn_k/dx for the piece's dofs (count entries).
  void shape(const Piece& p, double x, double* n, double* dn) const;
  // The rails' lateral displacement and slope at x from q (indexed by DofId).
  double displacement(const std::vector<double>& q, double x) const;
  double slope(const std::vector<double>& q, double x) const;

 private:
  // Row i's deck line as coefficients c0 + c1 x on DOFs (in the order of deck_lateral).
  void row_line(int row, std::vector<std::pair<DofId, std::array<double, 2>>>& out) const;
  const Viaduct& viaduct_;
  DeckRailOptions options_;
};

// A moving point's current piece, kept by a contact: update(x) on accepted steps (true when
// the DOFs changed; O(1) while x stays in the piece's range).
class DeckFollower {
 public:
  DeckFollower() = default;
  DeckFollower(const DeckRails* rails, double x);
  bool active() const { return rails_ != nullptr; }
  const DeckRails::Piece& piece() const { return piece_; }
  bool update(double x);
  void shape(double x, double* n, double* dn) const { rails_->shape(piece_, x, n, dn); }
  // Appends the DOFs of the `pieces` pieces after the current one in the direction of
  // travel (heading +1: increasing x), as far as the line goes.
  void ahead(int pieces, int heading, std::vector<DofId>& out) const;

 private:
  const DeckRails* rails_ = nullptr;
  DeckRails::Piece piece_;
};

}  // namespace railquake
