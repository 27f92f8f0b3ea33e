#include "ldvrig/nav/inertial/chi_square.hpp"

#include <cmath>

namespace ldvrig::nav {

double chi_square_quantile(int k, double z) {
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + z * std::sqrt(a);
  return k * c * c * c;
}

}  // namespace ldvrig::nav
