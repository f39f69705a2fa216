// A railway line as a sequence of structure blocks (model.md section 5, paper Fig. 9): one
// row per block, ordered by x, contiguous (each block starts where the previous one ends).
// Read from CSV (io/line_file.h) and validated on load (check_line); made by generate_line()
// from stated distributions and a seed (the shipped models/line_6300.csv).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace railquake {

enum class BlockType {
  rigid_frame,        // three-span rigid-frame viaduct, 24 m
  adjustment_girder,  // 8 m girder simply supported on its neighbours (no DOFs of its own)
  over_bridge,        // 30 m girder on rigid-frame piers (short period)
  river_bridge,       // high piers and girder (long period)
  pre_run,            // average properties of the line's start, standing for what precedes
  post_run,           // the same at the end
};
const char* to_string(BlockType t);  // "rigid_frame", "adjustment_girder", ...
std::optional<BlockType> parse_block_type(const std::string& s);

struct StructureBlock {
  std::string id;        // unique, e.g. "RF012"
  BlockType type = BlockType::rigid_frame;
  double x_start = 0.0;  // m along the line
  double length = 0.0;   // m, > 0
  double height = 0.0;   // m, deck above ground, > 0 (0 allowed for an adjustment girder)
  double mass = 0.0;     // kg, > 0 (of the whole block)
  double kh = 0.0;       // yield seismic coefficient, (0, 3]; unused for a girder
  double teq = 0.0;      // s, equivalent period, (0, 5]; unused for a girder
  // Skeleton shape (structure/trilinear.h SkeletonRatios), per block.
  double crack_ratio = 0.33, yield_secant_ratio = 0.38, post_yield_ratio = 0.02;
  double damping = 0.05;  // ratio of critical at the initial stiffness, [0, 0.5)
  double x_end() const { return x_start + length; }
  double x_centre() const { return x_start + 0.5 * length; }
  friend bool operator==(const StructureBlock&, const StructureBlock&) = default;  // exact
};

struct Line {
  std::string name;
  std::vector<StructureBlock> blocks;
  double x_start() const { return blocks.empty() ? 0.0 : blocks.front().x_start; }
  double x_end() const { return blocks.empty() ? 0.0 : blocks.back().x_end(); }
  // Index of the block containing x (a joint belongs to the block that starts there; x_end to
  // the last); -1 outside (and for NaN). Assumes a contiguous line (check_line).
  int block_at(double x) const;
  friend bool operator==(const Line&, const Line&) = default;  // exact, every field
};

// A problem of one row: what is wrong, and the row it is in (1-based: the first block is
// row 1, as the data rows of its CSV file count; 0 for a problem of the whole line).
struct LineProblem {
  int row = 0;
  std::string message;
};
// Every rule, checked block by block in line order (the first broken one is reported):
//   at least one block;
//   ids non-empty, of letters, digits and '_', '-', '.' only (so that they survive the CSV),
//     and unique;
//   every number finite; positive length and mass;
//   contiguous: |x_start(i) - x_end(i-1)| <= 1e-6 m (no gap, no overlap);
//   height > 0 for blocks with DOFs, >= 0 for an adjustment girder;
//   kh in (0, 3] and teq in (0, 5] for blocks with DOFs (any finite value for a girder);
//   the ratios as SkeletonRatios::IsValid (default ultimate ductility) and damping in
//     [0, 0.5), for every block;
//   an adjustment girder neither first nor last, and between two blocks with DOFs (not next
//     to another girder);
//   pre_run only first, post_run only last.
// Messages name the row, the block id, the field and its value, e.g.
//   "row 13, block 'RF012': kh must be in (0, 3], got 3.5".
// Empty when valid; the first problem otherwise.
std::optional<LineProblem> check_line(const Line& line);

// The generator of the model line (paper Fig. 9 in kind, not in its numbers). Layout, with
// n = the number of rigid-frame units and N = river_bridges + over_bridges:
//   PRE (pre_run, pre_run_length, from x = 0), then n + N units in line order, then POST
//   (post_run, post_run_length). A unit is a rigid frame RFiii (24 m) and an adjustment girder
//   AGiii (8 m), 32 m; bridge k = 0..N-1 (a river bridge RBj, 40 m, or an over bridge OBj,
//   30 m, each followed by its adjustment girder: 48 m / 38 m) replaces unit
//   floor((k + 0.5) (n + N) / N) (0-based), i.e. the bridges sit at the fractions
//   (k + 0.5) / N of the units; bridge k is a river bridge when
//   floor((k + 1) R / N + 1/2) - floor(k R / N + 1/2) = 1 (R = river_bridges: the R river
//   bridges spread among the N), so 4 + 4 alternate river, over, river, ... Ids count per
//   type from 1 (RF001, AG001, RB1, OB1; RF / AG with three digits at least), and PRE, POST.
//   n = floor((length - 48 R - 38 O) / 32 + 0.5) (O = over_bridges; the nearest integer,
//   halves up), so the line between the pre- and post-run is within 16 m of `length`
//   (6296 m with the defaults).
// Random values, from std::mt19937_64 seeded with `seed`: a uniform u = (next() >> 11) 2^-53
// in [0, 1); U[a, b] = a + (b - a) u; a normal z = sqrt(-2 ln(1 - u1)) cos(2 pi u2) from two
// uniforms (Box-Muller, the sine branch not used). Drawn block by block in line order, in
// the order written here (no std:: distributions: their algorithms differ between libraries;
// the numbers are bit-identical wherever mt19937_64 is and libm's log and cos round alike):
//   rigid frame: u0 < 0.9: height U[10.5, 12.5] m, else U[5, 10.5] m; kh U[0.5, 1.0];
//                Teq = 0.5 + 0.5 (height - 5) / 11 + 0.05 z, clamped to [0.5, 1.0] s;
//                mass 500 t + 25 t z, clamped to [450, 550] t.                (7 uniforms)
//   river bridge: 40 m; height U[14, 16] m, kh U[0.5, 0.7], Teq U[0.9, 1.0] s; mass 900 t
//                (3 uniforms).
//   over bridge:  30 m; height U[7, 9] m, kh U[0.8, 1.0], Teq U[0.5, 0.6] s; mass 700 t
//                (3 uniforms).
//   adjustment girder: 8 m, 120 t, height the mean of its two neighbours' heights, kh = teq
//                = 0 (unused); no draws.
//   pre-run / post-run: pre_run_length / post_run_length; height, kh, Teq the means of the
//                first / last min(10, n) rigid frames, mass their mean mass per metre times
//                the length; no draws.
//   every block: the default ratios of StructureBlock (0.33, 0.38, 0.02) and damping 0.05.
// The result passes check_line. models/line_6300.csv is generated_line_csv (io/line_file.h)
// of the default options (seed 1).
struct LineGeneratorOptions {
  std::string name = "model line";  // without line breaks
  double length = 6300.0;  // m, of the line between pre- and post-run, (0, 1e6]
  int river_bridges = 4;   // 0..100
  int over_bridges = 4;    // 0..100
  double pre_run_length = 200.0, post_run_length = 200.0;  // m, (0, 1e5]
  std::uint64_t seed = 1;
  // The ranges above, and room for at least one rigid-frame unit (n >= 1).
  bool IsValid(std::string* error) const;
};
// std::invalid_argument unless options.IsValid.
Line generate_line(const LineGeneratorOptions& options);

}  // namespace railquake
