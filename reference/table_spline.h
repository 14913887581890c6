// The spline a lift table is fitted with (program.table_fit): Reinsch's
// cubic, least Int S''^2 (the thesis's), or the quintic of least Int S'''^2
// (the jerk), for the fits from rest to rest (docs/lift-tables.md, "The
// quintic fit"). A header of its own: the program spec names it without
// the table fit's header.
#pragma once

namespace coscad {

enum class TableSpline { cubic, quintic };
const char* table_spline_name(TableSpline s);  // "cubic", "quintic"

}  // namespace coscad
