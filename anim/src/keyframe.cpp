#include "roadloop/anim/keyframe.hpp"

namespace roadloop::anim {

std::string_view modeName(Mode mode) {
  switch (mode) {
    case Mode::Linear:
      return "linear";
    case Mode::Bezier:
      return "bezier";
    case Mode::Circular:
      return "circular";
  }
  return "linear";
}

}  // namespace roadloop::anim
