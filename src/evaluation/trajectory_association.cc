#include "evaluation/trajectory_association.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pdlvo {
namespace {

bool StampsNonDecreasing(const Trajectory& trajectory) {
  return std::is_sorted(trajectory.begin(), trajectory.end(),
                        [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
}

// The first index j minimising |stamps[j] - s|, as numpy's argmin over the
// whole array. With sorted stamps, |stamps[j] - s| (rounded) does not increase
// for stamps below s and does not decrease from the first stamp >= s on, so
// the candidates are that first stamp and the first of the run of equal
// differences just below it.
size_t NearestIndex(const Trajectory& searched, double s) {
  const auto above = std::lower_bound(
      searched.begin(), searched.end(), s,
      [](const StampedPose& pose, double value) { return pose.t < value; });
  const size_t k = static_cast<size_t>(above - searched.begin());
  if (k == 0) return 0;
  auto diff = [&](size_t j) { return std::abs(searched[j].t - s); };
  size_t below = k - 1;
  while (below > 0 && diff(below - 1) == diff(below)) --below;
  if (k == searched.size() || diff(below) <= diff(k)) return below;
  return k;
}

}  // namespace

std::vector<IndexPair> AssociateByTime(const Trajectory& ref, const Trajectory& est,
                                       double max_diff) {
  if (!StampsNonDecreasing(ref) || !StampsNonDecreasing(est)) {
    throw std::invalid_argument("AssociateByTime: timestamps must not decrease");
  }
  std::vector<IndexPair> pairs;
  if (ref.empty() || est.empty()) return pairs;
  const bool iterate_ref = est.size() > ref.size();
  const Trajectory& iterated = iterate_ref ? ref : est;
  const Trajectory& searched = iterate_ref ? est : ref;
  for (size_t i = 0; i < iterated.size(); ++i) {
    const size_t j = NearestIndex(searched, iterated[i].t);
    if (std::abs(searched[j].t - iterated[i].t) <= max_diff) {
      pairs.push_back(iterate_ref ? IndexPair{i, j} : IndexPair{j, i});
    }
  }
  return pairs;
}

TrajectoryPair SelectPairs(const Trajectory& ref, const Trajectory& est,
                           const std::vector<IndexPair>& pairs) {
  TrajectoryPair selected;
  selected.ref.reserve(pairs.size());
  selected.est.reserve(pairs.size());
  for (const IndexPair& pair : pairs) {
    selected.ref.push_back(ref.at(pair.ref));
    selected.est.push_back(est.at(pair.est));
  }
  return selected;
}

}  // namespace pdlvo
