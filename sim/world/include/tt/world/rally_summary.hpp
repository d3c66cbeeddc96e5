// Scoring of a rally: one outcome per serve and the summary of issue 7
// (serves reachable, hit, returned onto the opponent's half, landing error
// to the target, racket intercept error at contact).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tt/world/contact.hpp"
#include "tt/world/return_flight.hpp"

namespace tt::world {

struct ServeOutcome {
  int serve = 0;
  bool reachable = false;     ///< stroke point inside the arm's reach
  bool has_feedback = false;  ///< drive feedback covered this serve
  ContactResult contact;
  std::optional<ReturnFlight> ret;  ///< set when the racket hit the ball

  [[nodiscard]] bool hit() const { return contact.hit.has_value(); }
  [[nodiscard]] bool returned() const { return ret && ret->result == ReturnResult::kOpponentHalf; }
};

/// Median of the values (mean of the middle two for an even count); NaN if empty.
double median(std::vector<double> values);
/// The p-quantile (0..1) by linear interpolation between order statistics; NaN if empty.
double quantile(std::vector<double> values, double p);

struct RallySummary {
  int serves = 0;
  int with_feedback = 0;
  int reachable = 0;
  int hit = 0;                         ///< of all serves
  int hit_reachable = 0;               ///< of the reachable ones
  int returned = 0;                    ///< onto the opponent's half, of all serves
  int returned_reachable = 0;          ///< of the reachable ones: the issue's 95 % figure
  double return_rate_reachable = 0.0;  ///< returned_reachable / reachable (NaN if none)
  double landing_error_median = 0.0;   ///< m, over returned balls
  double landing_error_p90 = 0.0;
  double intercept_error_median = 0.0;  ///< m, face offset at contact, over hits
  double intercept_error_p90 = 0.0;
};

RallySummary summarize(const std::vector<ServeOutcome>& outcomes);

/// Human-readable table, with the goals of issue 7 beside the figures.
std::string formatSummary(const RallySummary& s);

}  // namespace tt::world
