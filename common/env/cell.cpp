#include "common/env/cell.h"

namespace irvic::env {

const char* colour_name(Colour c) {
  switch (c) {
    case Colour::Red: return "red";
    case Colour::Green: return "green";
    case Colour::Blue: return "blue";
    case Colour::Purple: return "purple";
    case Colour::Yellow: return "yellow";
    case Colour::Grey: return "grey";
  }
  return "?";
}

const char* object_type_name(ObjectType t) {
  static const char* const names[kNumObjectTypes] = {
      "unseen", "empty", "wall", "floor", "door", "key", "ball", "box", "goal", "lava", "agent"};
  const auto i = static_cast<int>(t);
  return i < kNumObjectTypes ? names[i] : "?";
}

}  // namespace irvic::env
