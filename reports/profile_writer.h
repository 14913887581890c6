// The cam profile of coscad profile as files: the rows as CSV text and the
// outline as SVG text (cam-fixed frame, origin on the cam axis). Reads the
// rows the engine computed; never calls the model.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/case.h"
#include "reference/cam_geometry.h"
#include "reference/cam_program.h"

namespace coscad {

// The CSV: two comment lines (the version; what lift was cut, the frame and
// the follower offset), the header, one line per row. `machined`: the
// lift-error mode of a machined lift, or nullopt for the ideal program.
std::string profile_csv(const std::vector<ProfileRow>& rows, const CamProgram& program, const CamGeometry& g,
                        std::optional<LiftErrorMode> machined);

// The SVG: the cam outline, its base circle, the pitch curve and the roller
// at the cam angle of `at`, in millimetres.
std::string profile_svg(const std::vector<ProfileRow>& rows, const CamGeometry& g, const ProfileRow& at);

}  // namespace coscad
