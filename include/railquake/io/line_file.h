// Line database files (CSV): one header line naming the columns, then one row per block.
//   id,type,x_start,length,height,mass,kh,teq[,crack_ratio,yield_secant_ratio,post_yield_ratio,damping]
// The header names the columns present, in any order: the first eight are required, the last
// four optional (absent: StructureBlock's defaults 0.33, 0.38, 0.02, 0.05). Fields are
// separated by ',', blanks around a field are ignored, no quoting.
// Units SI (m, kg, s); `type` one of structure/line.h's BlockType names. Blank lines and
// lines starting with '#' (after blanks) are skipped: comments; the first comment before the
// header of the form "# name: <text>" sets Line::name (text trimmed of blanks).
// Every problem is one ModelError "file:line:col: ... [rule]" (1-based), with rules
//   header  no header line, an empty, unknown or repeated column name (at its column), or a
//           required column missing (at column 1);
//   format  a row with another number of fields than the header (at the first extra field,
//           or one past the end of the row when it has too few);
//   number  a field that is not a finite decimal number (as std::from_chars reads it, a
//           leading '+' allowed; at the field);
//   enum    an unknown type (at the field);
//   line    check_line's problem (the whole message), at its row's line, column 1; a file
//           with no rows at the header's line.
#pragma once

#include <string>
#include <vector>

#include "railquake/io/model_file.h"  // ModelError
#include "railquake/structure/line.h"

namespace railquake {

// A missing or unreadable file is a ModelError too (rule file-not-readable, no position).
Line load_line(const std::string& path);
// `file` names the text in errors.
Line parse_line(const std::string& text, const std::string& file);
// CSV text of a line (all columns), readable by parse_line; 17 significant digits, so that
// parse_line(line_csv(L)) == L for every L that passes check_line (whose name has no line
// break and no blanks at its ends). "# name: ..." first when the name is not empty.
std::string line_csv(const Line& line);
// The same with comment lines after the name line, each written "# " + text (or "#" when
// the text is empty); a text must not contain a line break nor start with "name:"
// (std::invalid_argument).
std::string line_csv(const Line& line, const std::vector<std::string>& comments);

// The file `railquake line generate` writes (models/line_6300.csv for the default options):
// the name, comments saying how it was made (seed, options, the command, the distributions,
// counts and lengths), then line_csv(generate_line(options)).
std::string generated_line_csv(const LineGeneratorOptions& options);

}  // namespace railquake
