#pragma once
// Linear nearest-neighbour search, the one every planner's tree uses (as OMPL's
// NearestNeighborsLinear): elements 0 .. n-1 are scanned in index order and the first one of
// least distance wins, so ties go to the oldest node and a plan depends on nothing but the
// tree. An element whose distance is +infinity (a pruned node) is never selected.
#include <cstddef>
#include <limits>

namespace ece::motion_planner {

struct Nearest {
  int index = -1;  // -1: no element with a finite distance
  double distance = std::numeric_limits<double>::infinity();
};

// distance(i) -> double for i in [0, n).
template <class Distance>
Nearest nearestLinear(std::size_t n, const Distance& distance) {
  Nearest best;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = distance(i);
    if (d < best.distance) {
      best.distance = d;
      best.index = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace ece::motion_planner
