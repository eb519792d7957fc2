#include "grft/dem/medium.hpp"

#include <cmath>
#include <string>

#include "grft/core/error.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/core/units.hpp"
#include "grft/dem/schema_util.hpp"

namespace grft::dem {

bool Medium::IsValid(std::string* error) const {
  if (!schema::CheckRanges(*this, error)) return false;  // the declared ranges (medium.hpp)
  if (!(diameter_large_m >= diameter_small_m && diameter_large_m <= 4.0 * diameter_small_m))
    return ValidationFail(error, OutsideRange("diameter_large_m", diameter_large_m,
                                              "[" + FormatNumber(diameter_small_m) + ", " +
                                                  FormatNumber(4.0 * diameter_small_m) +
                                                  "] m (diameter_small_m to 4x it)"));
  return true;
}

double Medium::MassOf(double d) const { return density_kg_m3 * kPi / 6.0 * d * d * d; }

double Medium::MeanParticleVolume() const {
  auto v = [](double d) { return kPi / 6.0 * d * d * d; };
  return (1.0 - fraction_large) * v(diameter_small_m) + fraction_large * v(diameter_large_m);
}

Medium MediumFromToml(const TomlDoc& doc) {
  Medium m;
  schema_util::DeclareKeys(doc, "", m);
  doc.Declare("provenance");  // free-form
  doc.RefuseUnknownKeys();    // before reading: a misspelled key is named as such
  schema::ReadToml(doc, "", m);
  m.source = doc.source();
  if (!(m.diameter_large_m >= m.diameter_small_m && m.diameter_large_m <= 4.0 * m.diameter_small_m))
    throw Error(doc.Where("diameter_large_m") + ": " + FormatNumber(m.diameter_large_m) +
                " is outside [" + FormatNumber(m.diameter_small_m) + ", " +
                FormatNumber(4.0 * m.diameter_small_m) + "] (diameter_small_m to 4x it)");
  std::string err;
  if (!m.IsValid(&err)) throw Error(doc.source() + ": " + err);
  return m;
}

Medium LoadMedium(const std::filesystem::path& path) {
  return MediumFromToml(TomlDoc::FromFile(path));
}

}  // namespace grft::dem
