#include "grft/rft3d/law.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/core/units.hpp"

namespace grft::rft3d {

namespace {

constexpr int kMaxOrder = 4;  // |m|, n <= 4: 2 × 41 basis functions at most

// Whether the mirror symmetry (β, γ) → (−β, π − γ) allows a term: under it
// cos(2mβ + nγ) → (−1)^n cos(2mβ + nγ) and sin → −(−1)^n sin, and α_z must
// be even, α_x odd (docs/rft3d.md).
bool Allowed(char letter, int m, int n) {
  if (n < 0 || std::abs(m) > kMaxOrder || n > kMaxOrder) return false;
  if (n == 0 && m < 0) return false;                       // repeats m > 0
  const bool even_n = n % 2 == 0;
  switch (letter) {
    case 'A': return even_n;                               // cos, α_z
    case 'B': return !even_n;                              // sin, α_z
    case 'C': return !even_n;                              // cos, α_x
    case 'D': return even_n && !(m == 0 && n == 0);        // sin, α_x (sin 0 = 0)
    default: return false;
  }
}


}  // namespace

std::string FourierTerm::Name() const {
  std::string s(1, letter);
  s += m < 0 ? "m" + std::to_string(-m) : std::to_string(m);
  s += std::to_string(n);
  return s;
}

FourierTerm ParseTermName(const std::string& name, const std::string& where) {
  auto bad = [&](const std::string& why) {
    return Error(where + ": coefficient '" + name + "': " + why +
                 " (names are A|B|C|D, then m (negative as m1), then n, e.g. A10, Bm11)");
  };
  if (name.size() < 3 || std::string("ABCD").find(name[0]) == std::string::npos)
    throw bad("not a coefficient name");
  FourierTerm t;
  t.letter = name[0];
  std::size_t i = 1;
  int sign = 1;
  if (name[i] == 'm') {
    sign = -1;
    ++i;
  }
  if (name.size() != i + 2 || !std::isdigit(static_cast<unsigned char>(name[i])) ||
      !std::isdigit(static_cast<unsigned char>(name[i + 1])))
    throw bad("not a coefficient name");
  t.m = sign * (name[i] - '0');
  t.n = name[i + 1] - '0';
  if (t.m == 0 && sign < 0) throw bad("write m = 0 as 0");
  if (!Allowed(t.letter, t.m, t.n))
    throw bad("not a term of the series (orders up to " + std::to_string(kMaxOrder) +
              "; A: cos, n even; B: sin, n odd; C: cos, n odd; D: sin, n even; n = 0 needs m >= 0)");
  return t;
}

std::vector<FourierTerm> SeriesBasis(int order_beta, int order_gamma) {
  if (order_beta < 0 || order_beta > kMaxOrder || order_gamma < 0 || order_gamma > kMaxOrder)
    throw Error("series order (" + std::to_string(order_beta) + ", " + std::to_string(order_gamma) +
                ") is outside [0, " + std::to_string(kMaxOrder) + "] in each of beta and gamma");
  std::vector<FourierTerm> out;
  for (char letter : {'A', 'B', 'C', 'D'})
    for (int n = 0; n <= order_gamma; ++n)
      for (int m = -order_beta; m <= order_beta; ++m)
        if (Allowed(letter, m, n)) out.push_back({letter, m, n, 0.0});
  SortTerms(&out);
  return out;
}

void SortTerms(std::vector<FourierTerm>* terms) {
  // By letter, then n, then m descending (Li's order B11, B01, B−11).
  std::stable_sort(terms->begin(), terms->end(), [](const FourierTerm& a, const FourierTerm& b) {
    if (a.letter != b.letter) return a.letter < b.letter;
    if (a.n != b.n) return a.n < b.n;
    return a.m > b.m;
  });
}

LiSeries LiSeries::Generic(double zeta_N_m3) {
  const lift::Li2013Coefficients k = lift::Li2013Coefficients::Generic();
  LiSeries s;
  s.zeta_N_m3 = zeta_N_m3;
  s.terms = {{'A', 0, 0, k.A00}, {'A', 1, 0, k.A10}, {'B', 1, 1, k.B11},
             {'B', 0, 1, k.B01}, {'B', -1, 1, k.Bm11}, {'C', 1, 1, k.C11},
             {'C', 0, 1, k.C01}, {'C', -1, 1, k.Cm11}, {'D', 1, 0, k.D10}};
  return s;
}

LiSeriesEvaluator::LiSeriesEvaluator(const LiSeries& s)
    : zeta_(s.zeta_N_m3), order_beta_(s.order_beta()), order_gamma_(s.order_gamma()) {
  for (const FourierTerm& t : s.terms)
    terms_.push_back({t.m + kMaxOrder, t.n, t.is_cos(), t.for_z(), t.value});
}

Alpha LiSeriesEvaluator::operator()(double cb, double sb, double cg, double sg) const {
  // e^{i(2mβ + nγ)} = w^m u^n with w = e^{2iβ}, u = e^{iγ}. Complex numbers
  // by hand: std::complex's operator* calls __muldc3 (the C99 NaN/inf
  // recovery) without -ffast-math.
  struct Cx {
    double re, im;
  };
  auto mul = [](Cx a, Cx b) { return Cx{a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; };
  const Cx w{cb * cb - sb * sb, 2.0 * sb * cb}, u{cg, sg};
  Cx wp[2 * kMaxOrder + 1], up[kMaxOrder + 1];
  wp[kMaxOrder] = {1.0, 0.0};
  for (int m = 1; m <= order_beta_; ++m) {
    wp[kMaxOrder + m] = mul(wp[kMaxOrder + m - 1], w);
    wp[kMaxOrder - m] = {wp[kMaxOrder + m].re, -wp[kMaxOrder + m].im};  // |w| = 1
  }
  up[0] = {1.0, 0.0};
  for (int n = 1; n <= order_gamma_; ++n) up[n] = mul(up[n - 1], u);
  double ax = 0.0, az = 0.0;
  for (const Term& t : terms_) {
    const Cx e = mul(wp[t.m_index], up[t.n]);
    const double f = t.cos ? e.re : e.im;
    (t.z ? az : ax) += t.value * f;
  }
  return {zeta_ * ax, zeta_ * az};
}

Alpha LiSeries::Evaluate(double cb, double sb, double cg, double sg) const {
  return LiSeriesEvaluator(*this)(cb, sb, cg, sg);
}

Alpha LiSeries::EvaluateAngles(double beta, double gamma) const {
  return Evaluate(std::cos(beta), std::sin(beta), std::cos(gamma), std::sin(gamma));
}

int LiSeries::order_beta() const {
  int o = 0;
  for (const auto& t : terms) o = std::max(o, std::abs(t.m));
  return o;
}

int LiSeries::order_gamma() const {
  int o = 0;
  for (const auto& t : terms) o = std::max(o, t.n);
  return o;
}

bool LiSeries::IsValid(std::string* error) const {
  if (!(zeta_N_m3 > 0) || !std::isfinite(zeta_N_m3))
    return ValidationFail(error, OutsideRange("zeta_N_m3", zeta_N_m3, "(0, inf)"));
  if (terms.empty()) return ValidationFail(error, "the series has no terms");
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const auto& t = terms[i];
    if (!Allowed(t.letter, t.m, t.n))
      return ValidationFail(error, "term " + t.Name() + " is not a term of the series");
    if (!std::isfinite(t.value))
      return ValidationFail(error, "coefficient " + t.Name() + " is not finite");
    for (std::size_t j = 0; j < i; ++j)
      if (terms[j].letter == t.letter && terms[j].m == t.m && terms[j].n == t.n)
        return ValidationFail(error, "coefficient " + t.Name() + " is given twice");
  }
  return true;
}

// ---- parameter sets -------------------------------------------------------

namespace {
// The top level of a 3D RFT set; [coefficients], [provenance] and
// [covariance] are tables of their own (term names, free-form strings, the
// covariance block).
struct SetHeader {
  std::string name, description;
  Rft3dModel model = Rft3dModel::LI2013;
  double zeta_N_m3 = 1e6;
  template <class A>
  void Describe(A& a) {
    a.Visit("name", name, schema::Doc("short name of the set"));
    a.Visit("description", description, schema::Doc("one line: what the set is"));
    a.Visit("model", model, schema::Doc("the element law").Required());
    a.Visit("zeta_N_m3", zeta_N_m3,
            schema::Doc("zeta = alpha_z(beta = 0, gamma = 90 deg) [N/m^3]").Range(1e-300, 1e15).Required());
  }
};
}  // namespace

Rft3dSet ParseRft3dSet(const std::string& text, const std::string& source) {
  const TomlDoc d = TomlDoc::FromString(text, source);
  for (const char* table : {"coefficients", "provenance", "covariance"}) d.Declare(table);
  SetHeader h;
  for (const auto& f : schema::ListFields(h)) d.Declare(f.key);  // hints name undeclared keys only
  schema::ReadToml(d, "", h);
  Rft3dSet s;
  s.source_file = source;
  s.name = h.name;
  s.description = h.description;
  s.law.zeta_N_m3 = h.zeta_N_m3;
  if (auto coeffs = d.root()["coefficients"].as_table()) {
    for (const auto& [k, v] : *coeffs) {
      const std::string key(k.str());
      FourierTerm t = ParseTermName(key, d.Where("coefficients." + key));
      t.value = d.Number("coefficients." + key, -1e6, 1e6);
      s.law.terms.push_back(t);
    }
    if (s.law.terms.empty()) throw Error(d.Where("coefficients") + ": no coefficients");
    SortTerms(&s.law.terms);  // TOML tables do not keep the file's order
  } else if (d.Has("coefficients")) {
    throw Error(d.Where("coefficients") + ": must be a table of numbers");
  } else {
    s.law.terms = LiSeries::Generic(s.law.zeta_N_m3).terms;
  }
  std::string err;
  if (!s.law.IsValid(&err)) throw Error(Located(source, 0, err));
  if (auto prov = d.root()["provenance"].as_table()) {
    for (const auto& [k, v] : *prov) {
      const std::string key(k.str());
      auto str = v.value<std::string>();
      if (!str) throw Error(d.Where("provenance." + key) + ": provenance values must be strings");
      s.provenance.emplace_back(key, *str);
    }
  }
  {
    std::vector<std::string> all;
    for (const auto& t : s.law.terms) all.push_back(t.Name());
    ReadCovarianceTable(d, all, &s.covariance_parameters, &s.covariance);
  }
  d.RefuseUnknownKeys();
  return s;
}

Rft3dSet LoadRft3dSet(const std::filesystem::path& path) {
  return ParseRft3dSet(ReadFile(path, kMaxTextInputBytes), path.string());
}

std::string ToToml(const Rft3dSet& s) {
  std::ostringstream os;
  if (!s.name.empty()) os << "name = " << TomlQuote(s.name) << "\n";
  if (!s.description.empty()) os << "description = " << TomlQuote(s.description) << "\n";
  os << "model = " << TomlQuote(std::string(EnumName(Rft3dModel::LI2013))) << "\n";
  os << "# alpha = zeta * (dimensionless series); zeta = alpha_z(beta = 0, gamma = 90 deg)\n";
  os << "zeta_N_m3 = " << TomlNumber(s.law.zeta_N_m3) << "\n\n[coefficients]\n";
  for (const auto& t : s.law.terms) os << t.Name() << " = " << TomlNumber(t.value) << "\n";
  if (!s.provenance.empty()) {
    os << "\n[provenance]\n";
    for (const auto& [k, v] : s.provenance) os << TomlKey(k) << " = " << TomlQuote(v) << "\n";
  }
  os << CovarianceTableToToml(s.covariance_parameters, s.covariance,
                              "covariance of the dimensional coefficients zeta * c [(N/m^3)^2]");
  return os.str();
}

// ---- element laws -----------------------------------------------------------

namespace {
const LiSeries& Checked(const LiSeries& s) {
  std::string err;
  if (!s.IsValid(&err)) throw Error("Li 2013 law: " + err);
  return s;
}
}  // namespace

LiElementLaw::LiElementLaw(LiSeries series)
    : series_(Checked(series)), eval_(series_) {}

PlaneStress LiElementLaw::Stress(double cb, double sb, double cg, double sg, double depth) const {
  const Alpha a = eval_(cb, sb, cg, sg);
  return {-a.x_N_m3 * depth, a.z_N_m3 * depth};
}

std::string LiElementLaw::Describe() const {
  std::ostringstream os;
  os << "Li 2013 RFT, zeta = " << FormatNumber(series_.zeta_N_m3) << " N/m^3, " << series_.terms.size()
     << " Fourier terms (order " << series_.order_beta() << ", " << series_.order_gamma() << ")";
  return os.str();
}

PlateElementLaw::PlateElementLaw(std::shared_ptr<const lift::PlateLaw> law) : law_(std::move(law)) {
  if (!law_) throw Error("plate element law: no plate law given");
}

PlaneStress PlateElementLaw::Stress(double cb, double sb, double cg, double sg, double depth) const {
  if (std::fabs(sg) > 1e-9 || cg <= 0)
    throw Error("the thesis's plate stresses (Chapter IV) apply to horizontal motion only; an element "
                "moves at gamma = " +
                FormatNumber(RadToDeg(std::atan2(sg, cg))) +
                " deg (use the Li 2013 law for this motion)");
  const double beta = std::atan2(sb, cb);
  const double alpha = beta > 0 ? beta : beta + kPi;  // leading face tangent angle (lift/plate_law.hpp)
  const lift::PlateTraction t = law_->Evaluate(alpha, depth);
  if (!t.ok) throw Error("plate law " + law_->Describe() + ": " + t.message);
  return {t.f.fx_Pa, t.f.fz_Pa};
}

std::string PlateElementLaw::Describe() const { return "thesis plate stresses: " + law_->Describe(); }

}  // namespace grft::rft3d
