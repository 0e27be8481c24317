#pragma once
// Storage for arrays that a vertex insert grows in the middle (rings, their preview, the fill,
// the draw list): room for a sixty-fourth more elements, so that an insert moves the tail
// instead of copying everything to fresh pages (about 10 us a 4 KiB page on this project's
// machines: 40 ms for a 10^6-vertex ring). The room is address space only until used.

#include <cstddef>

namespace roadloop::geometry {

/// Capacity for n elements and a sixty-fourth more.
template <class V>
void reserveWithRoom(V& v, std::size_t n) {
  v.reserve(n + n / 64 + 16);
}

/// Room for `extra` more elements: when they do not fit, a sixty-fourth more than needed.
template <class V>
void roomFor(V& v, std::size_t extra) {
  if (v.size() + extra > v.capacity()) reserveWithRoom(v, v.size() + extra);
}

}  // namespace roadloop::geometry
