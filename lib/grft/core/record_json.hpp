// JSON of a Record (core/record.hpp). Header-only over nlohmann::json, which
// the command and the tests link (as core/schema_json.hpp).
#pragma once

#include <nlohmann/json.hpp>

#include "grft/core/record.hpp"

namespace grft {

inline nlohmann::json ToJson(const Record& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : r.fields()) std::visit([&](const auto& x) { j[k] = x; }, v);
  return j;
}

}  // namespace grft
