#include "services/motion_planner/acceptance.hpp"

#include <cmath>
#include <limits>

namespace ece::motion_planner {

SequentialAcceptance::SequentialAcceptance(double p0, double p1, double error, int max_runs)
    : step_success_(std::log(p1 / p0)),
      // p1 = 1: a failure is impossible under H1, so one failure rejects.
      step_failure_(p1 >= 1.0 ? -std::numeric_limits<double>::infinity() : std::log((1.0 - p1) / (1.0 - p0))),
      upper_(std::log((1.0 - error) / error)),
      lower_(std::log(error / (1.0 - error))),
      max_runs_(max_runs) {}

void SequentialAcceptance::add(bool success) {
  if (decision_ != Decision::kUndecided) return;
  ++runs_;
  if (success) ++successes_;
  llr_ += success ? step_success_ : step_failure_;
  if (llr_ >= upper_)
    decision_ = Decision::kAccept;
  else if (llr_ <= lower_ || runs_ >= max_runs_)
    decision_ = Decision::kReject;
}

std::string SequentialAcceptance::summary() const {
  const char* what = decision_ == Decision::kAccept   ? "accepted"
                     : decision_ == Decision::kReject ? "rejected"
                                                      : "undecided";
  return std::string(what) + " after " + std::to_string(runs_) + " replays, " + std::to_string(successes_) +
         " successes";
}

}  // namespace ece::motion_planner
