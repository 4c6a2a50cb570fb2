#pragma once
// OdometryOptions as a YAML file. The schema mirrors the structs: one map per
// nested options struct, keys named as the fields, e.g.
//
//   tracking:
//     cross_view: false
//     loss_scale: 7.5
//   ba:
//     iterations_per_level: 6
//   window_size: 7
//
// Sections: tracking (TrackingOptions), ba (WindowBAOptions), projection
// (ProjectionOptions), selection (SelectionOptions), pyramid (PyramidOptions);
// the other keys are the fields of OdometryOptions itself. Every key is
// optional (missing keys keep the built-in default); tracking.cameras is a list
// of rig indices, [] for all cameras.
#include <string>

#include "odometry/odometry.h"

namespace pdlvo {

// The built-in defaults overridden by the file. Raises InputError naming the
// file and the key on an unknown key, a value of the wrong type, a non-finite
// number or a value out of its range.
OdometryOptions ReadOdometryConfig(const std::string& path);

// The same from the text of a config file held in memory; `path` only names it in
// error messages.
OdometryOptions ParseOdometryConfig(const std::string& text, const std::string& path);

// Writes every option in the schema above, numbers in their shortest exact
// form, so that ReadOdometryConfig gives back identical options. `comment`
// (optional, may hold several lines) is written as a comment at the top.
void WriteOdometryConfig(const OdometryOptions& options, const std::string& path, const std::string& comment = "");

}  // namespace pdlvo
