// The vehicle file: one car's VehicleParameters as a strict-schema YAML map (one key per
// field of VehicleParameters, with the same name and SI units, and a `contact:` map for
// its WheelRailParameters). Every key is optional: a key left out keeps the struct's
// default, so an empty map is the default car. Checked at the door like a model file
// (style.md, habit 3): an unknown key, a wrong type, a NaN, a non-physical value, or a set
// of values that VehicleParameters::IsValid refuses gives one ModelError at the vehicle
// file's line and column. models/vehicle_shinkansen.yaml writes every field with its
// source tag; models/README.md is the reference.
//
// Schema (SI units except where the key says; "?" = optional, all keys are):
//   name?, description?: <string>       # informational
//   <every double of VehicleParameters>?: <number>   # body_mass, ..., intercar_damper_half_span
//   stopper_displacement?, stopper_force?: [<number>, ...]   # same length, >= 1
//   air_spring_stops?: true | false                           # the air-spring stroke stops
//   air_spring_bump_stroke?, air_spring_bump_force?,          # same length, >= 1, strokes
//   air_spring_rebound_stroke?, air_spring_rebound_force?: [<number>, ...]  # > their _gap
//   contact?:
//     nominal_radius?, contact_half_distance?, hertz_G?, reference_load?, f11?, f22?, f23?,
//     friction?, creep_speed_floor?, flange_clearance?, flange_height?,
//     rail_lateral_stiffness?, max_compression?: <number>
//     flange_angle_deg?: <number>       # degrees, in (0, 90); the struct holds radians
//     tread?: {conical: <gamma in [0, 1)>}
//           | {table: {eta: [...strictly increasing], radius_change: [...], angle_deg: [...]}}
#pragma once

#include <string>

#include "railquake/io/model_file.h"
#include "railquake/vehicle/car.h"

namespace railquake {

// Reads and parses a vehicle file; a missing or unreadable file is a ModelError too.
VehicleParameters load_vehicle(const std::string& path);
// Parses vehicle text; file_name_for_messages names it in errors.
VehicleParameters parse_vehicle(const std::string& text, const std::string& file_name_for_messages);

}  // namespace railquake
