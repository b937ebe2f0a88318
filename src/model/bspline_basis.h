// B-spline basis functions (The NURBS Book, A2.1 and A2.3), shared by the NURBS evaluation
// and the surface fitting.
#pragma once

#include <vector>

namespace facies::internal {

// The knot span index of t: knots[span] <= t < knots[span + 1], with the domain's end mapped
// into the last non-empty span.
int FindSpan(int count, int degree, double t, const std::vector<double>& knots);

// The non-zero basis functions and their derivatives up to `n` at t: ders[k][j] is the k-th
// derivative of N_{span - degree + j}.
std::vector<std::vector<double>> BasisDerivatives(int span, double t, int degree, int n,
                                                  const std::vector<double>& knots);

}  // namespace facies::internal
