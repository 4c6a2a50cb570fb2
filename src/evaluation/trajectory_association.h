#pragma once
// Timestamp association of two trajectories, as evo's
// sync.associate_trajectories (nearest-time method):
//
// - the shorter trajectory is iterated; when both have the same length the
//   second (the estimate) is iterated and the first (the reference) searched;
// - for each stamp s of the iterated one, the index j minimising
//   |t_j - s| over the searched one is taken, the first such j on ties
//   (numpy's argmin); the pair is kept if |t_j - s| <= max_diff;
// - a searched pose can thus be matched more than once; pairs come in the
//   order of the iterated trajectory.
#include <cstddef>
#include <vector>

#include "geometry/trajectory.h"

namespace pdlvo {

struct IndexPair {
  size_t ref = 0;  // index into the reference trajectory
  size_t est = 0;  // index into the estimated trajectory
};

// Both trajectories must have non-decreasing timestamps (the TUM reader
// guarantees it); throws std::invalid_argument otherwise. Returns no pairs
// when nothing matches.
std::vector<IndexPair> AssociateByTime(const Trajectory& ref, const Trajectory& est,
                                       double max_diff = 0.01);

// The associated poses as two equally long trajectories, pair k at index k.
struct TrajectoryPair {
  Trajectory ref;
  Trajectory est;
};
TrajectoryPair SelectPairs(const Trajectory& ref, const Trajectory& est,
                           const std::vector<IndexPair>& pairs);

}  // namespace pdlvo
