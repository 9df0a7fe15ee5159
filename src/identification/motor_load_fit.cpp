#include "seactl/identification/motor_load_fit.h"

#include <stdexcept>

namespace seactl::identification {

MotorLoadFit fit_motor_load(const std::vector<LineResponse>& lines, double kt, double max_frequency,
                            double structure_error) {
  std::vector<LineResponse> torque_per_angle = lines;
  for (LineResponse& l : torque_per_angle) {
    l.response *= kt;
    l.standard_error *= kt;
  }
  try {
    return fit_impedance(torque_per_angle, 0.0, max_frequency, structure_error);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("fit_motor_load: needs 3 lines or more");
  }
}

}  // namespace seactl::identification
