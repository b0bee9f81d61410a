// Building controllers by name from a plain key -> numbers map, so that a configuration layer (YAML, CLI) can
// fill it without the core knowing the file format.
//
// Every value is a list of doubles: a gain is one value (all joints) or one per joint, a flag is 0 or 1, a
// list of link indices is whole numbers. Keys not given keep the defaults of the controller's params struct.
// Unknown type, unknown key, wrong value size or a non-finite value -> std::invalid_argument naming it.
//
// Keys per type (see the params structs for meaning and defaults):
//   pd_gravity:        kv, kp, damp_velocity_error, parameter_scale
//   computed_torque:   kv, kp, parameter_scale, model_parameters
//   variable_structure: kv, kp, alpha, c1, phi (3), boundary_layer, parameter_scale, model_parameters
//   robot_mrac:        kv, kp, alpha, sigma_scale, sigma_offset, sigma_constant, q_weight
//   slotine_li:        lambda, k, gamma (1 or 10n), sigma, nu, initial_parameters (10n)
//   self_tuning_computed_torque: kv, kp, unknown_links, initial_unknown_parameters, regularize_inertia,
//                      inertia_floor
//   hold:              kv, kp
// parameter_scale (1 or n factors) scales the inertial parameters of the controller's model per link
// (scale_inertial_parameters); model_parameters (10n) replaces them. Both given is an error.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ntvarm/control/controller.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm {

using ControllerParams = std::map<std::string, std::vector<double>>;

/// The type names make_controller() accepts.
std::vector<std::string> controller_types();

/// The keys a type accepts (throws std::invalid_argument for an unknown type).
std::vector<std::string> controller_parameter_keys(const std::string& type);

/// `model` is the controller's model of the robot (the plant's, unless a mismatch is wanted).
std::unique_ptr<Controller> make_controller(const std::string& type, const Model& model,
                                            const ControllerParams& params = {});

}  // namespace ntvarm
