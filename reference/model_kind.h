// Which model a case runs (the case key model.kind): the full
// seven-degree-of-freedom model of docs/model.md (reference/cam_follower_system.h)
// or one of the reduced models of section 18 (reference/reduced_follower_system.h).
#pragma once

namespace coscad {

enum class ModelKind { seven_dof, one_mass, two_mass };

}  // namespace coscad
