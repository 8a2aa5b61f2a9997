#include "snell/math/polynomial.h"

#include <algorithm>
#include <cmath>

namespace snell {

Real eval_poly(const Real* c, int n, Real t) {
    Real v = c[n];
    for (int i = n - 1; i >= 0; --i) v = v * t + c[i];
    return v;
}

namespace {

// The one root in [a, b], where p(a) and p(b) differ in sign and p is monotonic: Newton
// steps, replaced by bisection whenever they would leave the shrinking bracket.
Real refine(const Real* c, const Real* dc, int n, Real a, Real b, Real fa) {
    Real t = 0.5 * (a + b);
    for (int it = 0; it < 200; ++it) {
        Real f = eval_poly(c, n, t);
        if (f == 0) return t;
        if ((f < 0) == (fa < 0))
            a = t, fa = f;
        else
            b = t;
        Real width = b - a;
        if (width <=
            2 * std::numeric_limits<Real>::epsilon() * std::max(std::abs(a), std::abs(b)))
            break;
        Real df = eval_poly(dc, n - 1, t);
        Real next = df != 0 ? t - f / df : 0.5 * (a + b);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (next == t) break;
        t = next;
    }
    return t;
}

}  // namespace

int poly_roots(const Real* c, int n, Real lo, Real hi, Real* roots) {
    while (n > 0 && c[n] == 0) --n;  // lower the degree when leading coefficients vanish
    if (n == 0) return 0;
    if (n == 1) {
        Real t = -c[0] / c[1];
        if (t > lo && t < hi) {
            roots[0] = t;
            return 1;
        }
        return 0;
    }
    // Critical points: the derivative's roots, recursively.
    Real dc[4];
    for (int i = 1; i <= n; ++i) dc[i - 1] = c[i] * i;
    Real crit[4];
    int nc = poly_roots(dc, n - 1, lo, hi, crit);
    Real ends[6];
    int ne = 0;
    ends[ne++] = lo;
    for (int i = 0; i < nc; ++i) ends[ne++] = crit[i];
    ends[ne++] = hi;
    int count = 0;
    Real fa = eval_poly(c, n, ends[0]);
    for (int i = 0; i + 1 < ne; ++i) {
        Real a = ends[i], b = ends[i + 1];
        Real fb = eval_poly(c, n, b);
        if (fa == 0 && i > 0 && a > lo) {
            // A critical point that is a root (a tangent) is not a crossing.
        } else if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) {
            Real t = refine(c, dc, n, a, b, fa);
            if (t > lo && t < hi) roots[count++] = t;
        }
        fa = fb;
    }
    return count;
}

}  // namespace snell
