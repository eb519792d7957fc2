#include "grft/fit/models.hpp"

#include "grft/core/error.hpp"

namespace grft::fit {

std::vector<ParameterInfo> ModelParameters(FitModel m) {
  // Upper limits are those ParseParameterSet accepts, so every fit result
  // can be written as a parameter set.
  constexpr double kMaxForceN = 1e5, kMaxStressPa = 1e9;
  switch (m) {
    case FitModel::EQ13:
      return {{"C_S_N", 0.0, kMaxForceN, true},
              {"C_F_N", 0.0, kMaxForceN, true},
              {"C_L_N", -kMaxForceN, kMaxForceN, true},
              {"gamma", 1e-9, 1e4, false}};
    case FitModel::EQ11:
    case FitModel::EQ12:
      return {{"C_S_Pa", 0.0, kMaxStressPa, true},
              {"C_F_Pa", 0.0, kMaxStressPa, true},
              {"gamma0_deg", 0.01, 89.99, false}};
    case FitModel::EQ10:
      return {{"C_N_Pa_s_per_m", 0.0, kMaxStressPa, true},
              {"C_L_Pa_s_per_m", 0.0, kMaxStressPa, true}};
  }
  return {};
}

std::string ParameterSection(FitModel m, RodPart part) {
  if (m == FitModel::EQ13) return std::string(EnumName(part));
  return "parameters";
}

}  // namespace grft::fit
