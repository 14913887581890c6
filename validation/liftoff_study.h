// The analytic lift-off case: a mass resting on a platform that
// moves as z = A sin(W t) feels N = m (g - W^2 z); it separates at
// t* = asin(g / (A W^2)) / W. RK45 and CVODE locate the separation as an
// event on N; the result gives both errors against t*.
#pragma once

#include <nlohmann/json_fwd.hpp>

namespace coscad {

nlohmann::json liftoff_study();

}  // namespace coscad
