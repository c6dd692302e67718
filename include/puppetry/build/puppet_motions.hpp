// puppetry — the paper's nine motions (Sect. 6.1, in Fig. 9's order): the default motion list of
// build_puppet (model, library and labels share it) and of the evaluation tools.
#pragma once

#include <string>
#include <vector>

namespace puppetry {

inline std::vector<std::string> puppet_motions() {
  return {"idle", "walk_forward", "walk_right", "walk_left", "run_forward", "run_right", "run_left", "jump_low", "jump_high"};
}

}  // namespace puppetry
