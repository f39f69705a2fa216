#include "railquake/io/synthesis_cache.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <system_error>
#include <thread>

#include <unistd.h>  // getpid

#include "railquake/base/error.h"  // ModelError
#include "railquake/base/field_text.h"
#include "railquake/base/hash.h"
#include "yaml_schema.h"  // read_file_bytes

namespace railquake {
namespace {

constexpr const char* kMagic = "railquake wave cache 1 ";

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

std::string body_of(const std::string& key, std::uint64_t seed, const GroundMotion& g) {
  std::string b;
  put_field(b, key);
  put_field(b, static_cast<long long>(seed));
  put_field(b, g.name);
  put_field(b, g.source);
  put_field(b, g.format);
  put_field(b, static_cast<long long>(g.processing.size()));
  for (const std::string& p : g.processing) put_field(b, p);
  put_field(b, g.dt);
  put_field(b, static_cast<long long>(g.acceleration.size()));
  for (double a : g.acceleration) put_field(b, a);
  return b;
}

// The wave of a cache file, or nullopt with `why` set.
std::optional<GroundMotion> read_cache(const std::filesystem::path& file, const std::string& key,
                                       std::uint64_t seed, std::string& why) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;  // a plain miss, nothing to say
  std::string text;
  try {
    // The readers' rules: a regular file only (a FIFO or a device in its place must not
    // hang the run), at most kMaxInputFileBytes, no NUL byte.
    text = io_detail::read_file_bytes(file.string(), "wave cache file");
  } catch (const ModelError& e) {
    why = e.what();
    return std::nullopt;
  }
  const std::string magic(kMagic);
  const std::size_t eol = text.find('\n');
  if (text.compare(0, magic.size(), magic) != 0 || eol != magic.size() + 16) {
    why = "its first line is not \"" + magic + "<checksum>\"";
    return std::nullopt;
  }
  const std::string body = text.substr(eol + 1);
  if (hash_hex(fnv1a64(body)) != text.substr(magic.size(), 16)) {
    why = "its checksum does not match its contents";
    return std::nullopt;
  }
  try {
    FieldReader r(body, "wave cache file");
    if (r.str() != key) {
      why = "it holds another key";
      return std::nullopt;
    }
    if (static_cast<std::uint64_t>(r.integer()) != seed) {
      why = "it holds another seed";
      return std::nullopt;
    }
    GroundMotion g;
    g.name = r.str();
    g.source = r.str();
    g.format = r.str();
    const long long np = r.integer_in(0, 1000);
    for (long long k = 0; k < np; ++k) g.processing.push_back(r.str());
    g.dt = r.real();
    const long long n = r.integer_in(2, static_cast<long long>(kMaxMotionSamples));
    g.acceleration.reserve(static_cast<std::size_t>(n));
    for (long long k = 0; k < n; ++k) g.acceleration.push_back(r.real());
    if (!r.end()) {
      why = "it has bytes after its last sample";
      return std::nullopt;
    }
    g.check();  // dt > 0 and finite, every sample finite
    return g;
  } catch (const std::invalid_argument& e) {
    why = e.what();
    return std::nullopt;
  }
}

// Writes the file whole or not at all; false with `why` set when it cannot.
bool write_cache(const std::filesystem::path& file, const std::string& body, std::string& why) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) {
    why = "cannot make its directory: " + ec.message();
    return false;
  }
  // Unique per process and thread, so that concurrent writers never share a temporary.
  std::ostringstream tmp_name;
  tmp_name << file.string() << ".tmp." << ::getpid() << "." << std::hash<std::thread::id>{}(std::this_thread::get_id());
  const std::filesystem::path tmp(tmp_name.str());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      why = "cannot create '" + tmp.string() + "'";
      return false;
    }
    out << kMagic << hash_hex(fnv1a64(body)) << "\n" << body;
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      why = "cannot write '" + tmp.string() + "'";
      return false;
    }
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    why = "cannot rename '" + tmp.string() + "' to it: " + ec.message();
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> synthesis_cache_directory() {
  const std::string own = env("RAILQUAKE_CACHE_DIR");
  if (own == "off") return std::nullopt;
  if (!own.empty()) return own;
  const std::string xdg = env("XDG_CACHE_HOME");
  if (!xdg.empty()) return (std::filesystem::path(xdg) / "railquake").string();
  const std::string home = env("HOME");
  if (!home.empty()) return (std::filesystem::path(home) / ".cache" / "railquake").string();
  return std::nullopt;
}

std::string synthesis_cache_key(const SynthesisFile& f, std::uint64_t seed) {
  std::string k;
  put_field(k, hash_hex(f.source_hash));
  put_field(k, static_cast<long long>(seed));
  put_field(k, railquake_code_identity());
  return hash_hex(fnv1a64(k));
}

CachedWave synthesise_cached(const SynthesisFile& f, std::uint64_t seed,
                             const std::optional<std::string>& directory) {
  CachedWave w;
  SynthesisOptions options = f.options;
  options.seed = seed;
  if (!directory) {
    w.motion = synthesise(f.target, options).motion;
    return w;
  }
  const std::string key = synthesis_cache_key(f, seed);
  const std::filesystem::path file = std::filesystem::path(*directory) / ("wave-" + key + ".txt");
  w.file = file.string();
  std::string why;
  if (std::optional<GroundMotion> g = read_cache(file, key, seed, why)) {
    w.motion = std::move(*g);
    w.from_cache = true;
    return w;
  }
  if (!why.empty())
    std::cerr << "railquake: note: the wave cache file '" << file.string() << "' is not used (" << why
              << "); synthesising the wave again\n";
  w.motion = synthesise(f.target, options).motion;
  if (!write_cache(file, body_of(key, seed, w.motion), why)) {
    std::cerr << "railquake: note: the wave is not cached: " << why << " (the cache file '" << file.string()
              << "'; RAILQUAKE_CACHE_DIR=off turns the cache off)\n";
    w.file.clear();
  }
  return w;
}

}  // namespace railquake
