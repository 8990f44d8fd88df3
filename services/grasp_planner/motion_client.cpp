#include "motion_client.hpp"

#include "common/convert/planning.hpp"
#include "services/grasp_planner/motion_feasibility.hpp"

#include <algorithm>
#include <thread>

namespace ece::grasp {

namespace {
using Clock = std::chrono::steady_clock;
constexpr auto kPoll = std::chrono::milliseconds(50);  // how often a wait looks at the cancel hook
}  // namespace

MotionClient::MotionClient(service::Context& ctx, const HardwareConfig& hw, std::chrono::milliseconds reply_timeout)
    : ctx_(ctx),
      hw_(hw),
      reply_timeout_(reply_timeout),
      id_(bus::uniqueClientId("grasp_planner")),
      state_(std::make_shared<Replies>()),
      requests_(ctx.participant(), bus::topics::kPlanRequest),
      replies_(ctx.participant(), bus::topics::kPlanReply,
               [st = std::weak_ptr<Replies>(state_), id = id_](ece::msg::PlanResult&& rep) {
                 auto s = st.lock();
                 if (!s || rep.request().client_id() != id) return;  // another client's reply
                 {
                   std::lock_guard lock(s->mutex);
                   const std::uint64_t seq = rep.request().sequence_number();
                   if (!s->pending.count(seq)) return;  // late, or a duplicate of one already taken
                   s->replies[seq] = std::move(rep);
                 }
                 s->cv.notify_all();
               }) {}

void MotionClient::startRequest() {
  trajectories_.clear();
  warned_ = false;
  unresponsive_.clear();
}

bool MotionClient::waitForServer(std::chrono::milliseconds timeout, const std::function<bool()>& cancel) const {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (requests_.matchedSubscribers() > 0 && replies_.matchedPublishers() > 0) return true;
    if (Clock::now() >= deadline || (cancel && cancel())) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::optional<ece::msg::PlanResult> MotionClient::call(ece::msg::PlanRequest request, std::chrono::milliseconds timeout,
                                                       const std::function<bool()>& cancel, std::string* error) {
  const auto deadline = Clock::now() + timeout;
  const std::uint64_t seq = ++sequence_;
  request.request().client_id(id_);
  request.request().sequence_number(seq);
  std::unique_lock lock(state_->mutex);
  state_->pending.insert(seq);
  const auto give_up = [&](const std::string& why) {
    state_->pending.erase(seq);
    state_->replies.erase(seq);
    *error = why;
    return std::nullopt;
  };
  // Resent with the same id after 200 ms, 400 ms, ... (at most every 2 s), as
  // bus::Client::call does: a reader that matched late never sees the first write.
  std::chrono::milliseconds resend_after(200);
  for (;;) {
    lock.unlock();
    const bool written = requests_.publish(request);
    lock.lock();
    if (!written) return give_up("the request could not be written on " + requests_.topic());
    const auto resend_at = std::min(deadline, Clock::now() + resend_after);
    while (Clock::now() < resend_at) {
      const auto until = std::min(resend_at, Clock::now() + kPoll);
      if (state_->cv.wait_until(lock, until, [&] { return state_->replies.count(seq) > 0; })) {
        ece::msg::PlanResult rep = std::move(state_->replies[seq]);
        state_->replies.erase(seq);
        state_->pending.erase(seq);
        return rep;
      }
      if (cancel && cancel()) return give_up("cancelled (the grasp planner is shutting down)");
    }
    if (Clock::now() >= deadline) return give_up("no reply within " + std::to_string(timeout.count()) + " ms");
    resend_after = std::min(resend_after * 2, std::chrono::milliseconds(2000));
  }
}

MotionVerdict MotionClient::check(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request) {
  MotionQueries q;
  try {
    q = motionQueries(graph, strategy, request, hw_);
  } catch (const std::exception& e) {
    return MotionVerdict::infeasible(std::string("motion model: ") + e.what());
  }
  if (!q.infeasible.empty()) return MotionVerdict::infeasible(q.infeasible);
  if (!unresponsive_.empty()) {
    // One timeout per grasp request: waiting again for each candidate is what made a
    // request with a busy motion planner take 21 s.
    return MotionVerdict::noAnswer("not asked: the motion planner did not answer for " + unresponsive_);
  }
  const auto waited_from = Clock::now();
  const auto waited = [&](MotionVerdict v) {
    v.waited_s = std::chrono::duration<double>(Clock::now() - waited_from).count();
    return v;
  };
  const auto wait = std::chrono::milliseconds(static_cast<long>(hw_.motion_check.server_wait_s * 1000));
  if (!waitForServer(wait, request.cancel)) {
    if (request.cancel && request.cancel()) return waited(MotionVerdict::noAnswer("cancelled"));
    if (!warned_) {
      ctx_.reportHealth(service::HealthLevel::kWarn, "motion_check",
                        "no motion_planner answers on " + std::string(bus::topics::kPlanRequest.name) +
                            ": check_motion applied the geometric checks only");
      warned_ = true;
    }
    return waited(MotionVerdict::feasible());
  }
  std::vector<ece::msg::Policy> policies;
  for (const MotionPhase& phase : q.phases) {
    std::string error;
    const auto reply = call(convert::toMsg(phase.request), reply_timeout_, request.cancel, &error);
    if (!reply) {
      unresponsive_ = strategy.describe();
      return waited(MotionVerdict::noAnswer(phase.name + ": " + error));
    }
    if (!reply->success()) return waited(MotionVerdict::infeasible(phase.name + ": " + reply->error()));
    policies.push_back(reply->policy());
  }
  trajectories_[strategy.describe()] = std::move(policies);
  return waited(MotionVerdict::feasible());
}

std::vector<ece::msg::Policy> MotionClient::trajectories(const GraspStrategy& strategy) const {
  const auto it = trajectories_.find(strategy.describe());
  return it == trajectories_.end() ? std::vector<ece::msg::Policy>{} : it->second;
}

}  // namespace ece::grasp
