// Real roots of polynomials up to degree 4, by isolation rather than closed forms: the
// roots of the derivative split an interval into pieces where the polynomial is
// monotonic, and each piece with a sign change holds exactly one root, found by
// safeguarded Newton steps. Unlike Ferrari's formula this loses no roots to cancellation,
// at any distance.
#pragma once

#include "snell/math/vector.h"

namespace snell {

// Coefficients c[0] + c[1] t + ... + c[n] t^n.
Real eval_poly(const Real* c, int n, Real t);

// Roots of the degree-n polynomial (n <= 4) in (lo, hi), ascending; returns their count.
// A root of even multiplicity (a tangent, where the sign does not change) is not
// reported.
int poly_roots(const Real* c, int n, Real lo, Real hi, Real* roots);

}  // namespace snell
