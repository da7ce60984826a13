#include "predict/muscle_drive.hpp"

namespace bodytwin::predict {

MuscleSet without_passive_torques(MuscleSet set) {
  for (auto& mu : set.muscles) {
    TorqueMuscleParams mp = mu.params();
    mp.passive_blend = 1.0;
    mu = TorqueMuscle(mp);
  }
  return set;
}

}  // namespace bodytwin::predict
