// The Disney BRDF's 2014 and 2012 variants (the reference shader disney.brdf): the per-sample entry point of disney_reference.h.
#include "shading/disney_reference.h"

namespace castline::shading {

Rgb disney_reference_lobe(const double* p, int64_t lobe, const Local& l, const Local& v) {
  return disney_reference_value(p, lobe, l, v);
}

}  // namespace castline::shading
