#pragma once
/// Natural modes of the passive car (nominal damping), named by the coordinate that carries most of
/// the mode's kinetic energy: heave, roll, pitch, or wheel hop of an axle.
#include <string>
#include <vector>

#include "semiactive/model/full_car_model.hpp"

namespace semiactive::model {

struct Mode {
  std::string name;                  ///< "heave", "roll", "pitch", "wheel hop (front, in phase)", ...
  double frequency_hz = 0.0;         ///< undamped natural frequency |lambda| / 2 pi [Hz]
  double damped_frequency_hz = 0.0;  ///< Im(lambda) / 2 pi [Hz]
  double damping_ratio = 0.0;        ///< -Re(lambda) / |lambda|
  std::vector<double> energy_share;  ///< 7, kinetic-energy share of each coordinate
};

/// The oscillatory modes (complex pairs, one per pair) and overdamped real modes, by frequency.
std::vector<Mode> passive_modes(const FullCarModel& model);

}  // namespace semiactive::model
