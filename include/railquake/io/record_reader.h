// Readers of recorded accelerograms into a GroundMotion (SI units). Every problem with a
// file is one ModelError "file:line:col: error: ... [rule]" (model_file.h), never a crash or
// a silent guess. Formats:
//   PEER AT2: any header lines, then the NPTS/DT line in any of its spellings
//     ("NPTS=  5372, DT= .0100 SEC,", "NPTS =  7500 , DT = .020 SEC ,", "4000 0.0100 NPTS, DT"),
//     then NPTS values in g (".1234E-02" allowed). Units: g (the format's definition) unless
//     a header line says "CM/S/S", "CM/SEC/SEC", "CM/S2" or "GAL".
//   K-NET / KiK-net ASCII (NIED): the 17-line header ("Sampling Freq(Hz) 100Hz", "Scale
//     Factor 7845(gal)/8223790", "Max. Acc. (gal) 36.185", "Duration Time(s) 138", ...), then
//     integer counts, 8 a line (the last line may be short). gal = counts x numerator /
//     denominator, then the mean of the whole record is removed (NIED's practice, so the
//     peak equals the header's Max. Acc.). KiK-net files (.EW1 .NS2 .UD2 ...) are the same
//     format and are named so by their extension.
//   Two-column text (time, acceleration) separated by blanks, tabs, commas or semicolons,
//     with an optional header line; the times must start at 0 or later and be uniformly
//     spaced (relative 1e-6 of dt); the unit is the user's (`unit`) or stated in the header
//     ("acc (g)", "[m/s2]", ...): if neither says, or they disagree, it is an error.
// Rules: file-not-readable, format, npts-dt, dt, number, truncated, extra-values, header,
// units, uniform-time, too-short.
#pragma once

#include <optional>
#include <string>

#include "railquake/io/model_file.h"
#include "railquake/seismic/ground_motion.h"

namespace railquake {

enum class RecordFormat { automatic, at2, knet, two_column };
const char* to_string(RecordFormat f);  // "auto", "at2", "knet", "two-column"
std::optional<RecordFormat> parse_record_format(const std::string& text);

struct RecordReadOptions {
  RecordFormat format = RecordFormat::automatic;  // automatic: by content (see detect)
  std::optional<AccelerationUnit> unit;           // two-column files only
};

// Reads the file at `path`. name = the file's stem, source = path.
GroundMotion read_record(const std::string& path, const RecordReadOptions& options = {});
// Parses text; `file` names it in messages and in GroundMotion::source.
GroundMotion parse_record(const std::string& text, const std::string& file,
                          const RecordReadOptions& options = {});

// The format of text by content: "Scale Factor" and "Sampling Freq" lines -> knet; an
// NPTS/DT line -> at2; two numbers on the first data line -> two_column. nullopt otherwise.
std::optional<RecordFormat> detect_record_format(const std::string& text);

}  // namespace railquake
