// Shared helpers of the C++ tests.
#pragma once

#include <algorithm>
#include <complex>
#include <vector>

#include <Eigen/Dense>

namespace bogie_test {

// Eigenvalues sorted by (real, imaginary) so two spectra can be compared entry by entry.
inline std::vector<std::complex<double>> sorted(const Eigen::VectorXcd& values) {
    std::vector<std::complex<double>> v(values.data(), values.data() + values.size());
    std::sort(v.begin(), v.end(), [](auto a, auto b) {
        return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
    });
    return v;
}

// Largest distance from any eigenvalue of a to the nearest of b, relative to |A|'s scale.
inline double spectral_distance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < a.size(); ++i) {
        double nearest = 1e300;
        for (Eigen::Index j = 0; j < b.size(); ++j) nearest = std::min(nearest, std::abs(a(i) - b(j)));
        worst = std::max(worst, nearest / std::max(1.0, std::abs(a(i))));
    }
    return worst;
}

// The eigenvalue of `values` nearest to `target`.
inline std::complex<double> nearest(const Eigen::VectorXcd& values, std::complex<double> target) {
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < values.size(); ++i)
        if (std::abs(values(i) - target) < std::abs(values(best) - target)) best = i;
    return values(best);
}

}  // namespace bogie_test
