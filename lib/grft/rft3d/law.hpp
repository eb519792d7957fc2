// Element laws of the 3D granular RFT: the stress on a small plate element
// at attack angle β moving in direction γ at depth |z| below a free surface.
//
// Li, Zhang & Goldman, "A terradynamics of legged locomotion on granular
// media", Science 339, 1408 (2013), their Eq. 2: for depth |z| > 0
//
//   σ_z = α_z(β, γ) |z|   (up),      σ_r = −α_x(β, γ) |z|   (along e_r),
//
// where e_r is the horizontal direction of the element's motion in its
// plane (α_x opposes it), β ∈ [−π/2, π/2] is the angle of the plate's line
// from the horizontal and γ ∈ [−π/2, π/2] the angle of the velocity below
// the horizontal (γ = π/2: straight down). docs/rft3d.md draws both; the
// frame in 3D is in rft3d.hpp.
//
// α is a Fourier series in 2β and γ (Li's supplementary Eq. S1 with the
// symmetry of the mirror x → −x, under which (β, γ) → (−β, π − γ), α_z is
// even and α_x odd):
//
//   α_z = ζ Σ_{m,n} [ A_{m,n} cos(2mβ + nγ) (n even) + B_{m,n} sin(2mβ + nγ) (n odd) ]
//   α_x = ζ Σ_{m,n} [ C_{m,n} cos(2mβ + nγ) (n odd)  + D_{m,n} sin(2mβ + nγ) (n even) ]
//
// with n ≥ 0, |m| <= M, and m ≥ 0 when n = 0 (cos(−2mβ) repeats cos(2mβ)).
// Li's generic first-order form (M = N = 1) keeps A00, A10, B11, B01, B−11
// and C11, C01, C−11, D10 (lift/li2013.hpp has their values; they sum so
// that α_z(0, π/2) = 1, so ζ [N/m³] is the vertical stress per depth on a
// horizontal plate pushed straight down). A fitted set (alpha_fit.hpp) may
// carry higher orders. Term names: letter, m (negative as "m1"), n, e.g.
// "Bm11" for B_{−1,1}.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "grft/core/enum_table.hpp"
#include "grft/lift/li2013.hpp"
#include "grft/lift/plate_law.hpp"

namespace grft::rft3d {

/// One term of the series: which α, cos or sin, the integers (m, n), and
/// its dimensionless coefficient.
struct FourierTerm {
  char letter = 'A';  ///< A, B (α_z: cos, sin) or C, D (α_x: cos, sin)
  int m = 0;
  int n = 0;
  double value = 0.0;
  bool for_z() const { return letter == 'A' || letter == 'B'; }
  bool is_cos() const { return letter == 'A' || letter == 'C'; }
  /// "A00", "Bm11", ...
  std::string Name() const;
};

/// Parses a term name ("A10", "Bm11", "D20"); throws grft::Error naming
/// `where` for a malformed name or a term the mirror symmetry forbids
/// (e.g. "A01": cos with odd n in α_z).
FourierTerm ParseTermName(const std::string& name, const std::string& where);

/// The terms of the series of order (M, N) allowed by the symmetry, all
/// with value 0, in a fixed order (α_z terms first): the basis a fit uses.
std::vector<FourierTerm> SeriesBasis(int order_beta, int order_gamma);
/// The canonical order of terms (letter, then n, then m descending), in
/// which SeriesBasis returns them and ParseRft3dSet stores them.
void SortTerms(std::vector<FourierTerm>* terms);

/// α_x, α_z in N/m³ (stress per unit depth).
struct Alpha {
  double x_N_m3 = 0.0;
  double z_N_m3 = 0.0;
};

/// Li's Fourier law: ζ times a dimensionless series.
struct LiSeries {
  double zeta_N_m3 = 1e6;
  std::vector<FourierTerm> terms;

  /// The generic first-order law of Li et al. (2013) scaled by ζ.
  static LiSeries Generic(double zeta_N_m3);
  /// α at (β, γ) [rad], given cos/sin of β and γ (no trigonometric calls:
  /// the terms are built from powers of e^{2iβ} and e^{iγ}).
  Alpha Evaluate(double cos_beta, double sin_beta, double cos_gamma, double sin_gamma) const;
  Alpha EvaluateAngles(double beta_rad, double gamma_rad) const;
  /// The largest |m| and n among the terms.
  int order_beta() const;
  int order_gamma() const;
  bool IsValid(std::string* error) const;
};

/// A series prepared for many evaluations (the element loop): the orders
/// and the terms' indices computed once. Same arithmetic, same bits as
/// LiSeries::Evaluate.
class LiSeriesEvaluator {
 public:
  explicit LiSeriesEvaluator(const LiSeries& series);
  Alpha operator()(double cos_beta, double sin_beta, double cos_gamma, double sin_gamma) const;

 private:
  struct Term {
    int m_index, n;  // m + max order, n
    bool cos, z;
    double value;
  };
  double zeta_;
  int order_beta_, order_gamma_;
  std::vector<Term> terms_;
};

/// The `model` key of a 3D RFT set (one law so far).
enum class Rft3dModel { LI2013 };
inline constexpr EnumTable<Rft3dModel, 1> kRft3dModelNames{{{{Rft3dModel::LI2013, "li2013"}}}};
constexpr const auto& EnumNames(Rft3dModel) { return kRft3dModelNames; }

/// Reads a 3D RFT parameter set (TOML):
///   name = "..."            # optional
///   description = "..."     # optional
///   model = "li2013"
///   zeta_N_m3 = 1.0e6       # > 0
///   [coefficients]          # dimensionless; the generic ones when absent
///   A00 = 0.206 ...
///   [provenance] ...        # strings, optional
///   [covariance]            # optional: of the dimensional coefficients ζ·c
///   parameters = ["A00", ...]   matrix = [[...], ...]
/// Every error names the file, the key and its line; a key outside these
/// is refused with the closest known one ("did you mean 'zeta_N_m3'?").
struct Rft3dSet {
  std::string name;
  std::string description;
  std::string source_file;
  LiSeries law;
  std::vector<std::pair<std::string, std::string>> provenance;
  std::vector<std::string> covariance_parameters;
  Eigen::MatrixXd covariance;  ///< (N/m³)² of the dimensional coefficients
};
Rft3dSet ParseRft3dSet(const std::string& toml_text, const std::string& source);
Rft3dSet LoadRft3dSet(const std::filesystem::path& path);
/// Round-trips through ParseRft3dSet.
std::string ToToml(const Rft3dSet& set);

/// The stress law an element feels, in its characteristic plane (rft3d.hpp):
/// stresses along e_r (horizontal, the direction of the in-plane motion) and
/// e_z (up) per unit area, at depth > 0.
struct PlaneStress {
  double r_Pa = 0.0;
  double z_Pa = 0.0;
};

class ElementLaw {
 public:
  virtual ~ElementLaw() = default;
  /// cos/sin of β ∈ [−π/2, π/2] (cos β >= 0) and of γ ∈ [−π/2, π/2]
  /// (cos γ >= 0); depth_m > 0. Throws grft::Error where the law does not
  /// apply (naming why).
  virtual PlaneStress Stress(double cos_beta, double sin_beta, double cos_gamma,
                             double sin_gamma, double depth_m) const = 0;
  virtual std::string Describe() const = 0;
};

/// Li 2013: σ_r = −α_x |z|, σ_z = α_z |z|.
class LiElementLaw final : public ElementLaw {
 public:
  explicit LiElementLaw(LiSeries series);
  PlaneStress Stress(double cb, double sb, double cg, double sg, double depth_m) const override;
  std::string Describe() const override;
  const LiSeries& series() const { return series_; }

 private:
  LiSeries series_;
  LiSeriesEvaluator eval_;
};

/// The thesis's own plate stresses (Chapter IV, Fig. 44-45: a table, the
/// Coulomb wedge model or Li's γ = 0 law, lift/plate_law.hpp) where they
/// apply: elements moving horizontally (|γ| <= 1e-9). A leading face at
/// Li's β has the thesis's tangent angle α = β (β > 0) or β + π (β < 0);
/// β = 0 at γ = 0 is not a leading face. Elsewhere Stress throws.
class PlateElementLaw final : public ElementLaw {
 public:
  explicit PlateElementLaw(std::shared_ptr<const lift::PlateLaw> law);
  PlaneStress Stress(double cb, double sb, double cg, double sg, double depth_m) const override;
  std::string Describe() const override;

 private:
  std::shared_ptr<const lift::PlateLaw> law_;
};

}  // namespace grft::rft3d
