#pragma once
// The gate of the filters' innovation tests.
namespace ldvrig::nav {

// Chi-square quantile for k degrees of freedom at the normal quantile z (Wilson-Hilferty).
double chi_square_quantile(int k, double z);

}  // namespace ldvrig::nav
