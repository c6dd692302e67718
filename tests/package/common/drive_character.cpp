// The translation unit scripts/compile-times.sh times as "a TU that only drives a character":
// the engine's per-frame code over the Character facade (character.hpp): the tracker frame in,
// the pose out into the engine's own transforms. Linking puppetry::compiled (PUPPETRY_COMPILED)
// it sees declarations only; the facade's definitions are compiled once in the compiled unit.
#include <puppetry/character.hpp>

namespace engine {

/// One engine tick: the tracker frame in, the character's local transforms out; returns the mode.
int tick(puppetry::Character& character, const puppetry::TrackerFrame& frame, puppetry::JointTransform<float>* local, int n) {
  const puppetry::CharacterState& s = character.update(frame);
  character.write_transforms(local, nullptr, n);
  return static_cast<int>(s.mode);
}

/// A render frame between tracker frames.
void render(puppetry::Character& character, double dt, puppetry::JointTransform<float>* world, int n) {
  character.advance(dt);
  character.write_transforms(nullptr, world, n);
}

}  // namespace engine
