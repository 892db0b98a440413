// The Disney BRDF's "mitsuba" variant: the per-sample entry point of disney_mitsuba.h.
#include "shading/disney_mitsuba.h"

namespace castline::shading {

Rgb disney_mitsuba_lobe(const double* p, int64_t lobe, const Local& l, const Local& v) {
  return disney_mitsuba_value(p, lobe, l, v);
}

}  // namespace castline::shading
