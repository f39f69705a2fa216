// A cache of synthesised waves. Synthesis (seismic/synthesis.h) costs seconds (spectrum II:
// 2.6 s, spectrum I: 9.1 s of CPU, benchmarks/results/motion.csv), and `railquake coupled`,
// `railquake study` and a catalogue problem made the same wave at every start. The wave is a
// pure function of the target file's bytes, the seed and the code, so it is kept in a file
// named by the hash of those three (FNV-1a 64 of the target file's bytes, the seed and the
// code version "railquake <version> (<git describe>)", as the study store names a case's
// code) and read back instead of being made again.
//
// Where: $RAILQUAKE_CACHE_DIR when set (the value "off" turns the cache off), else
// $XDG_CACHE_HOME/railquake, else $HOME/.cache/railquake; with none of them there is no
// cache. The file is `wave-<key>.txt`: a first line "railquake wave cache 1 <checksum>" (the
// FNV-1a 64 of the rest, 16 hex digits), then the wave's fields in exact text (name, source,
// format, processing, dt, every sample as %.17g: it reads back to the bit). Written to a
// temporary file beside it and renamed, so a reader (another thread or MPI rank) sees the
// whole file or none. A file that fails any check (its first line, its checksum, its key,
// its seed, its fields, a sample that is not finite) is not used: the wave is synthesised
// again and the file replaced, with one line on stderr saying why. A cache that cannot be
// written (a read-only directory) costs only the synthesis, and one line on stderr.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "railquake/io/synthesis_file.h"
#include "railquake/seismic/ground_motion.h"

namespace railquake {

// The cache directory from the environment, or nullopt when the cache is off.
std::optional<std::string> synthesis_cache_directory();

// The key of a wave: hash of the target file's bytes (f.source_hash), the seed and the code.
std::string synthesis_cache_key(const SynthesisFile& f, std::uint64_t seed);

struct CachedWave {
  GroundMotion motion;     // the synthesis result's motion, as synthesise() returns it
  bool from_cache = false; // read from the cache file
  std::string file;        // the cache file (read or written), "" without a cache
};

// synthesise(f.target, f.options with seed).motion, through the cache in `directory` (none:
// no cache). std::invalid_argument as synthesise().
CachedWave synthesise_cached(const SynthesisFile& f, std::uint64_t seed,
                             const std::optional<std::string>& directory = synthesis_cache_directory());

}  // namespace railquake
