// The translation unit scripts/compile-times.sh times as "a TU that only drives a character":
// it drives Controller<Recogniser<>> frame by frame and reads the pose, the way an engine's
// per-frame code does, and instantiates none of the default types itself when it links
// puppetry::compiled (PUPPETRY_COMPILED: extern templates, include/puppetry/detail/compiled.hpp).
#include <puppetry/control/controller.hpp>
#include <puppetry/recognition/recogniser.hpp>

namespace engine {
using Character = puppetry::Controller<puppetry::Recogniser<>>;

/// One engine tick: the tracker frame in, the character's pose out (local rotations).
int tick(Character& character, const puppetry::TrackerFrame& frame, double dt, Eigen::Quaterniond* local, int n) {
  const puppetry::CharacterState& s = character.update(frame, dt);
  const int m = static_cast<int>(s.pose.local.size()) < n ? static_cast<int>(s.pose.local.size()) : n;
  for (int j = 0; j < m; ++j) local[j] = s.pose.local[static_cast<std::size_t>(j)];
  return static_cast<int>(s.mode);
}
}  // namespace engine
