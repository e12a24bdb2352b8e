#pragma once
/// Where the extended observer's gain comes from: a gain file, checked against the car it is to run on,
/// or the requested design: a gain shipped in data/observers/ made with exactly these settings for this
/// car, else designed now; each design made once per process (the runs of many laws and threads share it,
/// and CSDP, which is not thread-safe, runs one design at a time).
#include <filesystem>
#include <string>

#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/design_settings.hpp"
#include "semiactive/observer/observer_gain.hpp"

namespace semiactive::observer_design {

/// What a configuration asks of the gain.
struct GainRequest {
  std::filesystem::path file;          ///< a gain file; empty: the design below
  observer::DesignSettings design;     ///< the design when no file is given (the sensors' noise in it)
  std::string origin;                  ///< the configuration's file and key, named in errors
  std::filesystem::path vehicle_file;  ///< the car's file, named when a gain file fits other parameters
};

/// The requested gain for `car` at `discrete`'s period and measurement set. A gain file made for another
/// vehicle, measurement set, period or damping range, or for other parameters of the same vehicle (its
/// error poles differ), throws std::invalid_argument "origin: gain file: reason"; load_gain's and
/// design_observer's errors pass through.
observer::ObserverGain observer_gain_for(const GainRequest& request, const model::FullCarModel& car,
                                         const model::DiscreteModel& discrete);

}  // namespace semiactive::observer_design
