#pragma once
/// The controller catalogue is a layer above the laws (catalogue/controller_factory.hpp); these names
/// remain for the command-line code that still calls them from the control namespace.
#include "semiactive/catalogue/controller_factory.hpp"

namespace semiactive::control {

using catalogue::controller_catalogue;
using catalogue::ControllerContext;
using catalogue::ControllerInfo;
using catalogue::make_controller;

}  // namespace semiactive::control
