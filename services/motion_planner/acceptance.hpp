#pragma once
// Wald's sequential probability ratio test of a plan's success rate, run on replays one at a
// time: H0: p = p0 (the target a returned plan must beat) against H1: p = p1 > p0, with
// error rates alpha = beta = error. The log-likelihood ratio moves by ln(p1 / p0) per success
// and ln((1 - p1) / (1 - p0)) per failure; the test accepts at ln((1 - error) / error) and
// rejects at ln(error / (1 - error)). A plan with p <= p0 is accepted with probability
// <= error (Wald 1945), so a search that offers candidates until one passes still returns a
// weak one with bounded probability per candidate -- which a fixed batch with a threshold
// does not bound.
//
//   SequentialAcceptance test(0.95, 0.98, 0.05, 600);
//   while (test.decision() == SequentialAcceptance::Decision::kUndecided) test.add(replayOnce());
#include <string>

namespace ece::motion_planner {

class SequentialAcceptance {
 public:
  enum class Decision { kUndecided, kAccept, kReject };
  // Requires 0 < p0 < p1 < 1 (p1 = 1 is allowed: one failure then rejects), 0 < error < 0.5,
  // max_runs >= 1.
  SequentialAcceptance(double p0, double p1, double error, int max_runs);
  // Records one replay; no effect once decided.
  void add(bool success);
  // Decision (truncation): a test still undecided after max_runs replays rejects, the
  // conservative side for a plan the robot will execute.
  Decision decision() const { return decision_; }
  int runs() const { return runs_; }
  int successes() const { return successes_; }
  // "rejected after 12 replays, 9 successes": what a failed plan's message says of the last
  // candidate the test turned down.
  std::string summary() const;

 private:
  double step_success_, step_failure_, upper_, lower_;
  int max_runs_;
  double llr_ = 0.0;
  int runs_ = 0, successes_ = 0;
  Decision decision_ = Decision::kUndecided;
};

}  // namespace ece::motion_planner
