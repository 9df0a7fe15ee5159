#pragma once

#include <string>

#include "seactl/config/number_text.h"
#include "seactl/identification/drive_response_fit.h"

namespace seactl::experiments {

/// An estimate as an identification file writes it: {value: V, ci95: H}, each to 6 digits.
inline std::string identification_estimate(const identification::Estimate& e) {
  return "{value: " + config::measured_text(e.value) + ", ci95: " + config::measured_text(e.ci95) +
         "}";
}

}  // namespace seactl::experiments
