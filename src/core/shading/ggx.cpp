// GGX conductor: the per-sample entry point of ggx.h's ggx_value.
#include "shading/ggx.h"

namespace castline::shading {

Rgb ggx_evaluate(const double* p, const Local& l, const Local& v) { return ggx_value(p, l, v); }

}  // namespace castline::shading
