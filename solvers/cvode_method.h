// CVODE's two linear multistep families (SUNDIALS CVODE guide, "Mathematical
// considerations"): BDF (orders 1-5, for stiff problems, Newton iteration)
// and Adams-Moulton (orders 1-12, nonstiff). A header of its own so that a
// case (engine/case.h) can name the choice without SUNDIALS' headers.
#pragma once

namespace coscad {

enum class CvodeMethod { bdf, adams };

}  // namespace coscad
