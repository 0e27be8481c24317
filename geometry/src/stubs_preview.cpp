// Temporary stubs until preview.cpp and compare.cpp land; the preview helper deletes this file.
#include "roadloop/geometry/compare.hpp"
#include "roadloop/geometry/preview.hpp"

namespace roadloop::geometry {
Preview preview(const Road&, const PreviewOptions& o) { return Preview{o.level, {}}; }
Comparison compare(const Road&, const Preview& p) { return Comparison{p.level}; }
}  // namespace roadloop::geometry
