#include <csg/polynomial.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace csg {

double evaluatePolynomial(const double* c, int degree, double x) {
    double value = c[degree];
    for (int i = degree - 1; i >= 0; --i) value = value * x + c[i];
    return value;
}

namespace {

// The single root of a polynomial that is monotone on [a, b] with fa and fb of opposite sign.
double refineRoot(const double* c, const double* derivative, int degree, double a, double b, double fa) {
    double x = 0.5 * (a + b);
    for (int iteration = 0; iteration < 100; ++iteration) {
        const double fx = evaluatePolynomial(c, degree, x);
        if (fx == 0.0) return x;
        // Keep the bracket: [a, b] always holds the sign change.
        if ((fx < 0.0) == (fa < 0.0)) {
            a = x;
            fa = fx;
        } else {
            b = x;
        }
        const double slope = evaluatePolynomial(derivative, degree - 1, x);
        double next = slope != 0.0 ? x - fx / slope : 0.5 * (a + b);
        // A Newton step that leaves the bracket (or lands on its ends) is replaced by bisection.
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (next == x || b - a <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b)))
            return next;
        x = next;
    }
    return x;
}

}  // namespace

int polynomialRoots(const double* c, int degree, double lo, double hi, double* roots) {
    // Leading coefficients that vanish lower the degree.
    while (degree > 0 && c[degree] == 0.0) --degree;
    if (degree <= 0 || !(lo <= hi)) return 0;
    if (degree == 1) {
        const double x = -c[0] / c[1];
        if (x >= lo && x <= hi) {
            roots[0] = x;
            return 1;
        }
        return 0;
    }
    double derivative[4];
    for (int i = 1; i <= degree; ++i) derivative[i - 1] = c[i] * i;
    double critical[4];
    const int criticalCount = polynomialRoots(derivative, degree - 1, lo, hi, critical);

    int count = 0;
    double a = lo;
    double fa = evaluatePolynomial(c, degree, a);
    if (fa == 0.0) roots[count++] = a;
    for (int piece = 0; piece <= criticalCount; ++piece) {
        const double b = piece < criticalCount ? critical[piece] : hi;
        const double fb = evaluatePolynomial(c, degree, b);
        if (fb == 0.0) {
            if (count == 0 || roots[count - 1] != b) roots[count++] = b;
        } else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0)) {
            roots[count++] = refineRoot(c, derivative, degree, a, b, fa);
        }
        a = b;
        fa = fb;
        if (count == degree) break;
    }
    return count;
}

}  // namespace csg
