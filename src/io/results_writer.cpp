#include "railquake/io/results_writer.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <system_error>

#include "railquake/integrators/sundials_library.h"
#include "railquake/version.h"

namespace railquake {
namespace {

std::string hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string json_number(double x, int significant_digits) {
  if (!std::isfinite(x)) return "null";  // JSON has no NaN or infinity
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", significant_digits, x);
  return buf;
}

std::string json_interval(double lo, double hi, int significant_digits) {
  if ((lo == 0.0 && hi == 0.0) || !std::isfinite(lo) || !std::isfinite(hi)) return "null";
  return "[" + json_number(lo, significant_digits) + ", " + json_number(hi, significant_digits) + "]";
}

ResultsWriter::ResultsWriter(const Model& model, std::filesystem::path directory,
                             std::shared_ptr<HistoryColumns> extra)
    : directory_(std::move(directory)),
      model_name_(model.name),
      model_file_(model.file),
      integrator_(to_string(model.integrator)),
      source_hash_(model.source_hash),
      names_(model.outputs.dofs),
      interval_(model.outputs.interval),
      extra_(std::move(extra)) {
  if (extra_) extra_values_.assign(extra_->names().size(), 0.0);
  const System& system = model.system;
  for (const auto& name : names_) {
    const auto d = system.find_dof(name);
    if (!d) throw ResultsError("results: output DOF '" + name + "' is not in the model");
    q_index_.push_back(*d);
    v_index_.push_back(system.num_dofs() + *d);  // y = [q, v, z] (assembler.h)
  }
  state_size_min_ = 2 * system.num_dofs();
  max_abs_q_.assign(names_.size(), 0.0);
  max_abs_v_.assign(names_.size(), 0.0);
  if (!(interval_ > 0.0)) throw ResultsError("results: the recording interval must be > 0");

  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec || !std::filesystem::is_directory(directory_)) {
    throw ResultsError("cannot create the output directory '" + directory_.string() +
                       "': " + (ec ? ec.message() : "a file of that name exists"));
  }
  const std::string path = partial(history_path()).string();
  history_ = std::fopen(path.c_str(), "w");
  if (history_ == nullptr) {
    throw ResultsError("cannot create '" + path + "': " + errno_text());
  }
  bool ok = std::fputs("t", history_) >= 0;
  for (const auto& name : names_) {
    ok = ok && std::fprintf(history_, ",%s.q,%s.v", name.c_str(), name.c_str()) >= 0;
  }
  if (extra_) {
    for (const auto& name : extra_->names()) {
      ok = ok && std::fprintf(history_, ",%s", name.c_str()) >= 0;
    }
  }
  ok = ok && std::fputc('\n', history_) != EOF;
  if (!ok) {
    const std::string reason = errno_text();
    std::fclose(history_);
    history_ = nullptr;
    std::remove(path.c_str());
    throw ResultsError("cannot write '" + path + "': " + reason);
  }
}

ResultsWriter::~ResultsWriter() {
  // Not finished (an exception, an abandoned run): nothing half-written stays behind.
  if (history_ != nullptr) std::fclose(history_);
  std::error_code ignored;
  std::filesystem::remove(partial(history_path()), ignored);
  std::filesystem::remove(partial(summary_path()), ignored);
}

bool ResultsWriter::fail_write(const std::string& what) {
  if (write_error_.empty()) write_error_ = what;
  return false;
}

bool ResultsWriter::on_output(double t, std::span<const double> y,
                              std::span<const double> yp) {
  if (history_ == nullptr) return fail_write("results: history.csv is already closed");
  if (static_cast<int>(y.size()) < state_size_min_) {
    return fail_write("results: state of size " + std::to_string(y.size()) +
                      " is smaller than the model's [q, v]");
  }
  // Decimate the integrator's grid to the recording interval; the tolerance absorbs the
  // rounding of grid times computed as t0 + i h.
  const double slack = 1e-6 * interval_;
  if (first_) {
    first_ = false;
    t_first_ = t;
    next_k_ = 1;
  } else {
    if (t < t_first_ + static_cast<double>(next_k_) * interval_ - slack) return true;
    next_k_ = static_cast<std::int64_t>(std::floor((t - t_first_ + slack) / interval_)) + 1;
  }

  bool ok = std::fprintf(history_, "%.17g", t) >= 0;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const double q = y[static_cast<std::size_t>(q_index_[i])];
    const double v = y[static_cast<std::size_t>(v_index_[i])];
    ok = ok && std::fprintf(history_, ",%.17g,%.17g", q, v) >= 0;
    // NaN compares false: keep it visible in the summary instead of dropping it.
    if (!(std::abs(q) <= max_abs_q_[i])) max_abs_q_[i] = std::abs(q);
    if (!(std::abs(v) <= max_abs_v_[i])) max_abs_v_[i] = std::abs(v);
  }
  if (extra_) {
    extra_->values(t, y, yp, extra_values_);
    for (double x : extra_values_) ok = ok && std::fprintf(history_, ",%.17g", x) >= 0;
  }
  ok = ok && std::fputc('\n', history_) != EOF;
  if (!ok) return fail_write("cannot write '" + partial(history_path()).string() + "': " + errno_text());
  ++rows_;
  return true;
}

void ResultsWriter::add_summary_section(const std::string& key, std::string json) {
  for (auto& [k, v] : sections_) {
    if (k == key) {
      v = std::move(json);
      return;
    }
  }
  sections_.emplace_back(key, std::move(json));
}

void ResultsWriter::finish(const RunSummary& run, const RunSummary* static_summary) {
  if (history_ != nullptr) {
    const bool flushed = std::fflush(history_) == 0 && std::ferror(history_) == 0;
    const std::string reason = flushed ? "" : errno_text();
    const bool closed = std::fclose(history_) == 0;
    history_ = nullptr;
    if (!flushed || !closed) {
      fail_write("cannot write '" + partial(history_path()).string() + "': " +
                 (flushed ? errno_text() : reason));
    }
  }
  if (!write_error_.empty()) throw ResultsError(write_error_);  // the destructor removes the partial files

  std::string json = "{\n";
  json += "  \"model\": {\"name\": " + json_string(model_name_) +
          ", \"file\": " + json_string(model_file_) +
          ", \"source_hash\": " + json_string("fnv1a64:" + hex64(source_hash_)) + "},\n";
  json += "  \"integrator\": " + json_string(integrator_) + ",\n";
  json += "  \"railquake_version\": " + json_string(kVersion) + ",\n";
  json += "  \"sundials_build\": " + json_string(linked_sundials().label()) + ",\n";
  json += "  \"static_equilibrium\": " + (static_summary ? static_summary->to_json() : "null") +
          ",\n";
  json += "  \"run\": " + run.to_json() + ",\n";
  json += "  \"outputs\": {\"interval\": " + json_number(interval_) +
          ", \"rows\": " + std::to_string(rows_) + ", \"history\": \"history.csv\",\n";
  for (int pass = 0; pass < 2; ++pass) {
    const auto& values = pass == 0 ? max_abs_q_ : max_abs_v_;
    json += pass == 0 ? "    \"max_abs_displacement\": {" : "    \"max_abs_velocity\": {";
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (i > 0) json += ", ";
      json += json_string(names_[i]) + ": " + (rows_ > 0 ? json_number(values[i]) : "null");
    }
    json += pass == 0 ? "},\n" : "}}";
  }
  for (const auto& [key, value] : sections_) json += ",\n  " + json_string(key) + ": " + value;
  json += "\n}\n";

  const std::string path = partial(summary_path()).string();
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw ResultsError("cannot create '" + path + "': " + errno_text());
  const bool written = std::fwrite(json.data(), 1, json.size(), f) == json.size() &&
                       std::fflush(f) == 0;
  const std::string reason = written ? "" : errno_text();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    throw ResultsError("cannot write '" + path + "': " + (written ? errno_text() : reason));
  }
  // Both whole: history first, so that a summary.json never names a history still partial.
  for (const auto& final_path : {history_path(), summary_path()}) {
    std::error_code ec;
    std::filesystem::rename(partial(final_path), final_path, ec);
    if (ec) {
      throw ResultsError("cannot rename '" + partial(final_path).string() + "' to '" + final_path.string() +
                         "': " + ec.message());
    }
  }
}

}  // namespace railquake
