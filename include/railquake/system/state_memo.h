#pragma once
// A component's memo of its last state query.
//
// On every accepted step the observers and the component itself ask a contact for the state
// of the same step: the derailment monitor, the coupled run's observer and the component's
// own accept_step (and the root functions, where events are located) each evaluated the
// contact law again at the same (t, q, v) (benchmarks/README.md, "The same state asked for
// twice"). The memo keeps the last result with the local state it came from; a query whose
// state is the same bit for bit gets it back instead of a new evaluation, so the answer is
// the one the evaluation gives.
//
// For a component whose state() reads t, q and v only (no rates: reads_dof_rates() false; no
// internals) and members that change only in its own non-const methods, each of which calls
// clear(). Not for concurrent use: a component belongs to one run.

#include <array>
#include <cstring>

#include "railquake/system/component.h"

namespace railquake {

template <class Result, int kMaxDofs>
class LocalStateMemo {
 public:
  // The stored result when s is the state it was made from (t, q and v compared bit for bit:
  // -0 and +0 differ, a NaN matches only the same NaN), else null.
  const Result* find(const LocalState& s) const {
    if (!valid_ || !s.z.empty()) return nullptr;
    const auto n = s.q.size();
    if (n != n_ || s.v.size() != n) return nullptr;
    if (std::memcmp(&t_, &s.t, sizeof(double)) != 0) return nullptr;
    if (n > 0 && (std::memcmp(q_.data(), s.q.data(), n * sizeof(double)) != 0 ||
                  std::memcmp(v_.data(), s.v.data(), n * sizeof(double)) != 0))
      return nullptr;
    return &result_;
  }

  // Remembers r as the result for s (not when s has internals or more than kMaxDofs DOFs:
  // then nothing is remembered and the next query evaluates).
  void store(const LocalState& s, const Result& r) {
    const auto n = s.q.size();
    if (!s.z.empty() || n > static_cast<std::size_t>(kMaxDofs) || s.v.size() != n) {
      valid_ = false;
      return;
    }
    t_ = s.t;
    n_ = n;
    if (n > 0) {
      std::memcpy(q_.data(), s.q.data(), n * sizeof(double));
      std::memcpy(v_.data(), s.v.data(), n * sizeof(double));
    }
    result_ = r;
    valid_ = true;
  }

  // Forgets the stored result: what the result depends on besides (t, q, v) has changed.
  void clear() { valid_ = false; }

  bool holds() const { return valid_; }

 private:
  bool valid_ = false;
  double t_ = 0.0;
  std::size_t n_ = 0;
  std::array<double, kMaxDofs> q_{}, v_{};
  Result result_{};
};

}  // namespace railquake
