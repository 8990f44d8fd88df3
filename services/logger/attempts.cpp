#include "services/logger/attempts.hpp"

#include "common/core/utc.hpp"

#include <algorithm>

namespace ece::logger {

namespace {

std::string text(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

}  // namespace

std::map<std::string, std::string> Attempt::record() const {
  std::map<std::string, std::string> r{{"plan_id", plan_id},
                                       {"attempt", std::to_string(index)},
                                       {"start_utc", formatUtc(start_ns, true)},
                                       {"result", result},
                                       {"objects_grasped", std::to_string(objects_grasped)},
                                       {"labelled_by", "logger (ece/held_objects)"}};
  if (end_ns > 0) {
    r["end_utc"] = formatUtc(end_ns, true);
    r["duration_s"] = std::to_string(static_cast<double>(end_ns - start_ns) / 1e9);
  }
  if (!object_type.empty()) r["object_type"] = object_type;
  if (!order_id.empty()) {
    r["order_id"] = order_id;
    r["task_attempt"] = std::to_string(task_attempt);
  }
  if (!final_mode.empty()) r["final_mode"] = final_mode;
  if (!detail.empty()) r["detail"] = detail;
  if (safety_stop) r["safety_stop"] = "true";
  return r;
}

void GraspAttempts::onExecutionEvent(const nlohmann::json& event, std::int64_t now_ns) {
  const std::string plan = text(event, "plan_id");
  const std::string type = text(event, "type");
  if (plan.empty()) return;
  auto it =
      std::find_if(open_.begin(), open_.end(), [&](const Attempt& a) { return a.plan_id == plan && a.end_ns == 0; });
  if (type == "EXEC_STARTED") {
    if (task_state_ == "TASK_DROP_OFF") return;  // the task manager's drop-off or retreat
    // A new start supersedes every attempt still settling: their window ends now.
    for (auto& a : open_) {
      if (a.end_ns == 0) a.result = "unfinished";
      ready_.push_back(a);
    }
    open_.clear();
    Attempt a;
    a.plan_id = plan;
    a.start_ns = now_ns;
    a.index = next_index_++;
    if (task_state_ == "TASK_EXECUTE") {
      a.order_id = task_order_;
      a.task_attempt = task_attempt_;
    }
    open_.push_back(a);
    return;
  }
  if (it == open_.end()) return;  // an event of a run that started before the logger did
  it->final_mode = text(event, "mode");
  if (!text(event, "detail").empty()) it->detail = text(event, "detail");
  if (type == "EXEC_SAFETY_STOP") it->safety_stop = true;
  if (type == "EXEC_SUCCEEDED" || type == "EXEC_FAILED") {
    it->end_ns = now_ns;
    it->result = type == "EXEC_SUCCEEDED" ? "succeeded" : "failed";
  }
}

void GraspAttempts::onHeldObjects(const nlohmann::json& h, std::int64_t now_ns) {
  const auto c = h.find("count");
  const std::uint32_t count = c != h.end() && c->is_number_unsigned() ? c->get<std::uint32_t>() : 0;
  for (auto& a : open_) {
    if ((a.end_ns == 0 || now_ns - a.end_ns <= settle_ns_) && count > a.objects_grasped) {
      a.objects_grasped = count;
      a.object_type = text(h, "object_type");
    }
  }
}

void GraspAttempts::onTaskStatus(const nlohmann::json& status) {
  task_state_ = text(status, "state");
  task_order_ = text(status, "order_id");
  const auto a = status.find("attempts");
  task_attempt_ = a != status.end() && a->is_number_unsigned() ? a->get<std::uint32_t>() : 0;
}

std::vector<Attempt> GraspAttempts::due(std::int64_t now_ns) {
  std::vector<Attempt> out = std::move(ready_);
  ready_.clear();
  for (auto it = open_.begin(); it != open_.end();) {
    if (it->end_ns > 0 && now_ns - it->end_ns > settle_ns_) {
      out.push_back(*it);
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

std::vector<Attempt> GraspAttempts::finish(std::int64_t now_ns) {
  std::vector<Attempt> out = due(now_ns);
  for (auto& a : open_) {
    if (a.end_ns == 0) a.result = "unfinished";
    out.push_back(a);
  }
  open_.clear();
  return out;
}

}  // namespace ece::logger
