#pragma once
// validate() with its pair search chosen, for tests that hold the fast paths to the all-pairs
// reference (they must report exactly the same problems). Private to roadloop::geometry.

#include "roadloop/geometry/validate.hpp"

namespace roadloop::geometry::detail {

/// How validate() finds the pairs of edges it decides exactly.
enum class PairSearch {
  Auto,      ///< what validate() does: chains on large roads, else sweep and prune, else the sweep
  AllPairs,  ///< every pair of edges with meeting boxes, O(n^2): the reference
  Prune,     ///< sweep and prune over x extents, never giving up
  Sweep,     ///< the Shamos-Hoey sweep flags edges, an exact pass decides around them
  Chains,    ///< monotone chains on any road, never giving up; else as Auto where they find a
             ///< contact
};

/// validate(road, options) with the given pair search.
Validation validateWith(const Road& road, const ValidateOptions& options, PairSearch search);

/// The chains' fast path alone, on any road: true when it proves that no two edges meet but
/// neighbours at their shared vertex (no zero-length edge, no collinear fold); false when it
/// finds another contact or the road has a non-finite or short ring.
bool chainsFindNoContact(const Road& road);

}  // namespace roadloop::geometry::detail
