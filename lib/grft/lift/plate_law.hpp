// Stresses on a plate element of an intruder moving horizontally through
// grains (thesis Sec. 4.4, Fig. 44-45), and the laws that give them.
//
// Frame and signs (drawn in docs/lift.md): the intruder moves in +x, z points
// up, depth below the free surface is positive. A plate element has tangent
// angle α ∈ [0, π] measured counter-clockwise from +x (α = 0: along the
// motion, leading face looking down; α = π/2: face-on; α = π: leading face
// looking up). Its leading face has outward unit normal and tangent
//
//   n(α) = (sin α, −cos α),    t(α) = (cos α, sin α)   (t points to the
//                                                        plate's upper edge).
//
// σ is the normal (compressive, > 0) stress the grains exert on the leading
// face; τ is the shear stress, > 0 when it pushes the face along +t (grains
// sliding up the face relative to the plate). μ_peff = τ/σ (Fig. 44B) is then
// negative near α = 0 and positive for α > ~60°, as in the thesis. The
// lab-frame traction per unit area (Fig. 45) is f = −σ n + τ t:
//
//   f_x(α) = −σ sin α + τ cos α,      f_z(α) = σ cos α + τ sin α,
//
// so drag = −f_x > 0 and lift = f_z (> 0 up).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/table.hpp"
#include "grft/lift/monotone_cubic.hpp"

namespace grft::lift {

/// Lab-frame traction per unit area from σ, τ at tangent angle α (Fig. 45).
struct LabStress {
  double fx_Pa = 0.0;  ///< along the motion (+x); < 0 is drag
  double fz_Pa = 0.0;  ///< up (+z); > 0 is lift
};
LabStress ResolveToLab(double alpha_rad, double sigma_Pa, double tau_Pa);
/// The inverse: σ = −f_x sin α + f_z cos α, τ = f_x cos α + f_z sin α.
void ResolveToPlate(double alpha_rad, const LabStress& f, double* sigma_Pa, double* tau_Pa);

/// One evaluation of a plate law.
struct PlateTraction {
  double sigma_Pa = 0.0;
  double tau_Pa = 0.0;
  LabStress f;
  bool ok = true;       ///< false where the law is not valid (see message)
  std::string message;  ///< why not, when !ok
};

/// A plate stress law: the traction on a leading-face element at tangent
/// angle α and depth (below the free surface). Implementations: TablePlateLaw
/// (σ(α), τ(α) from a table), WedgePlateLaw (the Coulomb wedge model, Sec.
/// 4.5) and Li2013PlateLaw (3D granular RFT, Li, Zhang & Goldman 2013).
/// All three scale linearly with depth (Sec. 4.4: "assuming linear
/// dependence of the stress on depth").
class PlateLaw {
 public:
  virtual ~PlateLaw() = default;
  /// Traction at α ∈ [0, π] [rad] and depth_m >= 0 below the free surface.
  virtual PlateTraction Evaluate(double alpha_rad, double depth_m) const = 0;
  /// Angles where the law is not smooth (table knots, regime boundaries);
  /// shape integrals split their quadrature panels there.
  virtual std::vector<double> BreakpointsRad() const { return {}; }
  /// One line naming the law and its parameters.
  virtual std::string Describe() const = 0;
};

/// A plate law from a model rather than a table: the Coulomb wedge model
/// (Sec. 4.5, wedge_model.hpp) or Li 2013's 3D RFT (li2013.hpp).
enum class PlateModel { WEDGE, LI2013 };
inline constexpr EnumTable<PlateModel, 2> kPlateModelNames{
    {{{PlateModel::WEDGE, "wedge"}, {PlateModel::LI2013, "li2013"}}}};
constexpr const auto& EnumNames(PlateModel) { return kPlateModelNames; }

/// σ(α), τ(α) tabulated at a reference depth, interpolated by Steffen's
/// monotone cubic (no overshoot), scaled by depth / reference depth.
class TablePlateLaw final : public PlateLaw {
 public:
  /// alpha in rad, strictly increasing within [0, π]; reference depth > 0.
  TablePlateLaw(std::vector<double> alpha_rad, std::vector<double> sigma_Pa,
                std::vector<double> tau_Pa, double reference_depth_m, std::string source);

  PlateTraction Evaluate(double alpha_rad, double depth_m) const override;
  std::vector<double> BreakpointsRad() const override { return sigma_.knots(); }
  std::string Describe() const override;

  /// σ, τ at the reference depth (no depth scaling); α must be in range.
  double SigmaAtReference(double alpha_rad) const { return sigma_(alpha_rad); }
  double TauAtReference(double alpha_rad) const { return tau_(alpha_rad); }
  double reference_depth_m() const { return reference_depth_m_; }
  double alpha_min_rad() const { return sigma_.x_min(); }
  double alpha_max_rad() const { return sigma_.x_max(); }
  const std::string& source() const { return source_; }

 private:
  MonotoneCubic sigma_, tau_;
  double reference_depth_m_;
  std::string source_;
};

/// A plate table read from CSV.
struct PlateTable {
  std::vector<double> alpha_rad, sigma_Pa, tau_Pa;
  double depth_m = -1.0;  ///< from `# depth_m:` metadata; -1 when absent
  std::string source;
};

/// Reads columns alpha_deg, sigma_Pa, tau_Pa (other columns are ignored).
/// @throws grft::Error with FILE:LINE for a missing column, α outside
/// [0°, 180°], α not strictly increasing, fewer than 2 rows, or a bad
/// depth_m metadata value.
PlateTable ReadPlateTable(const std::filesystem::path& path);
/// Same, from a parsed table (its source names it in errors).
PlateTable PlateTableFrom(const Table& table);

/// Writes a table of σ, τ and f_x, f_z at the given angles from any law at
/// depth_m (columns alpha_deg, sigma_Pa, tau_Pa, fx_Pa, fz_Pa, mu_peff) with
/// the metadata given plus depth_m. Throws if the law is invalid anywhere.
Table MakePlateTable(const PlateLaw& law, const std::vector<double>& alpha_deg, double depth_m,
                     const std::vector<std::pair<std::string, std::string>>& metadata);

}  // namespace grft::lift
