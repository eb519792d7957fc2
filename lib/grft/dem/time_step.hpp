// The DEM's one time-step rule (thesis Sec. 3.2): every set-up (beds,
// experiments, the validations, the two-sphere check of the LAMMPS mapping)
// picks its time step here, from the largest impact speed it expects.
#pragma once

#include "grft/dem/system.hpp"

namespace grft::dem {

/// dt = t_c(v_max) / steps_per_contact (ChooseTimeStep: the Hertz contact
/// time of the two lightest grains at the largest expected impact speed
/// v_max), and the engine's guard told the same v_max (EngineOptions::IsValid
/// then demands at least min_steps_per_contact steps per contact at it).
inline void SetTimeStep(const Scene& scene, double max_impact_speed_m_s, double steps_per_contact,
                        EngineOptions* options) {
  options->max_impact_speed_m_s = max_impact_speed_m_s;
  options->dt_s = ChooseTimeStep(scene, max_impact_speed_m_s, steps_per_contact);
}

}  // namespace grft::dem
