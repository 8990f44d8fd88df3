#pragma once
// The graph the grasp planner works on: the latest valid one, plus why the latest received
// one was rejected (so a request made before any valid graph arrived can say so). Written by
// the graph poller, read by the request handler.
#include "common/ece_graph/ece_graph.hpp"

#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace ece::grasp {

class GraphStore {
 public:
  void accept(std::shared_ptr<const EceGraph> g) {
    std::lock_guard lock(mutex_);
    graph_ = std::move(g);
    last_rejection_.clear();
  }
  void reject(const std::string& why) {
    std::lock_guard lock(mutex_);
    last_rejection_ = why;
  }
  std::pair<std::shared_ptr<const EceGraph>, std::string> get() const {
    std::lock_guard lock(mutex_);
    return {graph_, last_rejection_};
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const EceGraph> graph_;
  std::string last_rejection_;
};

}  // namespace ece::grasp
