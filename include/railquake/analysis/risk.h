// Seismic risk of the line: a hazard curve times the fragility curves (the event tree).
//
// Hazard: lambda(x) = the annual frequency of earthquakes whose PGA at the line exceeds x
// (m/s^2), tabulated at x_1 < ... < x_n and read as a power law between points (log-log
// linear): on segment i, lambda = lambda_i (x / x_i)^-k_i, k_i = ln(lambda_i / lambda_i+1) /
// ln(x_i+1 / x_i) > 0.
//   - extrapolate (the default): below x_1 and above x_n the end segment's power law goes on
//     (lambda -> infinity as x -> 0, -> 0 as x -> infinity);
//   - truncated (extrapolate false): only earthquakes with PGA >= x_1 are counted, and those
//     above x_n are counted as if their PGA were x_n, i.e. lambda_trunc(x) = lambda(x_1) for
//     x < x_1, lambda(x) on [x_1, x_n], 0 above x_n, with a point mass lambda(x_n) at x_n. It
//     keeps every tabulated earthquake in the event tree; for an increasing fragility it is a
//     lower bound of any hazard that agrees with the table on [x_1, x_n].
//
// Frequency of a damage state (the risk integral of Cornell et al. 2002, J. Struct. Eng.
// 128(4), and of Kennedy's seismic PRA): with
// the lognormal fragility P(x) = Phi(ln(x / theta) / beta) (analysis/fragility.h),
//   lambda_F = integral P(x) |d lambda / dx| dx,
// computed exactly on each power-law piece. With u = ln x, mu = ln theta, t = (u - mu) / beta
// and lambda = A e^{-k u} on [u_a, u_b], by parts (d(-lambda) = k A e^{-ku} du):
//   I = [-lambda Phi(t)]_a^b + (1 / beta) integral phi(t) A e^{-ku} du,
// and completing the square, -(u - mu)^2 / (2 beta^2) - k u
//   = -(u - mu + k beta^2)^2 / (2 beta^2) - k mu + k^2 beta^2 / 2, gives
//   I = lambda(u_a) Phi(t_a) - lambda(u_b) Phi(t_b)
//       + A e^{-k mu} e^{k^2 beta^2 / 2} [Phi(t_b + k beta) - Phi(t_a + k beta)],
// A e^{-k mu} being the piece's power law at theta. On (0, infinity) with one power law
// lambda = k0 x^-k this is k0 theta^-k exp(k^2 beta^2 / 2) (Cornell et al.'s closed form),
// the tests' oracle. Evaluated in log space (ln Phi with its asymptotic series below t = -30,
// differences of Phi from the tail that does not cancel) so that nothing overflows; the
// boundary terms telescope between pieces.
//
// Event tree (two damage states of increasing severity: derailment F_1, deviation F_2, a
// deviated car having derailed): the patterns of an earthquake are
//   safe (1 - F_1), derailment without deviation (F_1 - F_2), deviation (F_2).
// Where the two curves cross (different betas, as separate fits may give) F_2 is taken as
// min(F_1, F_2), exactly: the pieces are split at the crossing. The frequency of each pattern:
//   deviation = integral min(F_1, F_2) d lambda, derailment only = lambda_F1 - deviation,
//   safe = lambda(x_1) - (the part of lambda_F1 from PGA >= x_1): the earthquakes of the
//   table (PGA >= x_1) that damage nothing.
// So safe + derailment only + deviation = lambda(x_1) + below_table_frequency, the latter the
// derailments from PGA < x_1 (extrapolation only; 0 when truncated). The annual probability
// of a pattern is 1 - exp(-lambda) (Poisson arrivals); its expected damaged cars per year is
// lambda x the expected running cars on the line (parameters.md "Operation", 3.674; as
// expected_damaged_cars in fragility.h), and its loss per year that times its cost per car.
//
// Evaluation units: a unit whose PGA_L is x_L (study/pga_limit.h) is damaged by every
// earthquake with PGA >= x_L, at the annual frequency lambda(x_L) (lambda_trunc when
// truncated), with lambda(x_L) x the vehicle existing probability (0.0148 per 25 m unit)
// damaged cars per year. A unit with no limit (infinity: none up to the search's top) counts
// 0: a lower bound, since the search did not look above its top.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace railquake {

struct HazardCurve {
  std::vector<double> pga;               // m/s^2, > 0, strictly increasing
  std::vector<double> annual_frequency;  // 1/year, > 0, strictly decreasing
  // At least 2 points of the same count; finite.
  bool IsValid(std::string* error) const;
  // lambda(x), log-log interpolated; outside the table the end segments' power laws when
  // `extrapolate`, else lambda_trunc above. +infinity at x <= 0 when extrapolating; 0 at
  // x = +infinity. std::invalid_argument for an invalid curve or a NaN x.
  double frequency(double pga, bool extrapolate = true) const;
};

// P(x) = Phi(ln(x / theta) / beta), x and theta in m/s^2.
struct LognormalFragility {
  double theta = 0.0;  // median, > 0
  double beta = 0.0;   // log standard deviation (zeta), > 0
  bool IsValid(std::string* error) const;
  double probability(double x) const;
};

// Per damaged car, any currency unit; >= 0.
struct PatternCosts {
  double safe = 0.0;
  double derailment = 0.0;  // derailment without deviation
  double deviation = 0.0;
  bool IsValid(std::string* error) const;
};

struct RiskOptions {
  bool extrapolate = true;
  double expected_running_cars = 3.674;  // on the line (parameters.md "Operation"), >= 0
  double existing_probability = 0.0148;  // of a vehicle on a 25 m unit, in [0, 1]
  PatternCosts costs;
  bool IsValid(std::string* error) const;
};

// lambda_F = integral P(x) |d lambda|: std::invalid_argument for an invalid curve.
double damage_frequency(const HazardCurve& hazard, const LognormalFragility& fragility,
                        bool extrapolate = true);

struct PatternRisk {
  double frequency = 0.0;      // 1/year
  double probability = 0.0;    // annual, 1 - exp(-frequency)
  double expected_cars = 0.0;  // damaged cars per year: frequency x expected running cars
  double expected_loss = 0.0;  // per year: expected_cars x the pattern's cost per car
};

struct EventTreeRisk {
  double earthquake_frequency = 0.0;   // lambda(x_1): the earthquakes the tree divides
  double below_table_frequency = 0.0;  // derailments from PGA < x_1 (extrapolation only)
  PatternRisk safe;
  PatternRisk derailment;  // all derailments (F_1): derailment only + deviation; its loss theirs
  // Both unset when the deviation curve is not given (then the loss is unknown too).
  std::optional<PatternRisk> derailment_only, deviation;
  std::optional<double> expected_annual_loss;  // safe + derailment only + deviation
};

// std::invalid_argument for an invalid hazard, curve or options, or theta_2 < theta_1.
EventTreeRisk event_tree_risk(const HazardCurve& hazard, const LognormalFragility& derailment,
                              const std::optional<LognormalFragility>& deviation,
                              const RiskOptions& options = {});

// One evaluation unit's limits (m/s^2; infinity: none up to the search's top).
struct RiskUnit {
  int unit = 0;
  double x = 0.0;  // centre along the line, m
  double pga_derailment = std::numeric_limits<double>::infinity();
  double pga_deviation = std::numeric_limits<double>::infinity();
};

struct UnitRisk {
  int unit = 0;
  double x = 0.0;
  double derailment_frequency = 0.0, deviation_frequency = 0.0;      // lambda(PGA_L), 1/year
  double expected_derailed_cars = 0.0, expected_deviated_cars = 0.0;  // per year
};

// std::invalid_argument for a limit that is NaN or <= 0, or a deviation limit below the
// derailment limit (a deviated car has derailed).
std::vector<UnitRisk> unit_risks(const HazardCurve& hazard, const std::vector<RiskUnit>& units,
                                 const RiskOptions& options = {});

struct LineRisk {
  int units = 0;
  double expected_derailed_cars = 0.0, expected_deviated_cars = 0.0;  // per year, summed
};
LineRisk line_total(const std::vector<UnitRisk>& units);

}  // namespace railquake
