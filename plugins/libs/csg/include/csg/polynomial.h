#pragma once

// Real roots of polynomials of degree <= 4 on a bounded range, robustly: the roots of the
// derivative (found recursively) split the range into pieces on which the polynomial is
// monotone, and each piece whose ends differ in sign holds exactly one root, found by Newton
// steps safeguarded by bisection to full double precision. No closed-form formula is used, so
// there is no cancellation in resolvents and no lost root near a double one; a root of even
// multiplicity (a tangent) is reported only if the polynomial is exactly zero there.

namespace csg {

// coefficients[i] multiplies x^i; degree in [1, 4]. Writes the roots inside [lo, hi] in
// ascending order to `roots` (room for `degree` values) and returns their number.
int polynomialRoots(const double* coefficients, int degree, double lo, double hi, double* roots);

double evaluatePolynomial(const double* coefficients, int degree, double x);

}  // namespace csg
