// The cubic-spline softened kernel lives in the SDK (sdk/include/cloudfall/softened_gravity.hpp), shared with
// `tree`; these names keep direct's code and tests reading as before.
#pragma once

#include <cloudfall/softened_gravity.hpp>

namespace cloudfall::direct_gravity {

using softened_gravity::mean_softening_inverses;
using softened_gravity::min_r2;
using softened_gravity::PairInverses;
using softened_gravity::softened_pair;
using softened_gravity::softened_pair_at;
using softened_gravity::SoftenedPair;

}  // namespace cloudfall::direct_gravity
