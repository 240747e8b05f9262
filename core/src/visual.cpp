#include "ocelot/visual.hpp"

namespace ocelot {

// Out of line, so that the classes' type information lives in the core library and
// dynamic_cast from a plugin's object works across shared libraries.
VisualTrack::~VisualTrack() = default;
Visual::~Visual() = default;

}  // namespace ocelot
