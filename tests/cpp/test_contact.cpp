#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "bogie/contact.hpp"

using namespace bogie;

TEST_CASE("the default geometry is lambda(y) = lambda_e + lambda_2 y^2, odd in y") {
    const BogieParameters p;
    const ContactGeometry g = ContactGeometry::from_parameters(p);
    for (const double y : {-0.012, -0.004, 0.0, 0.003, 0.009}) {
        const double expected = (p.equivalent_conicity + p.conicity_quadratic * y * y) * y;
        CHECK(g.half_radius_difference(y) == doctest::Approx(expected).epsilon(1e-14));
        CHECK(g.half_radius_difference(-y) == doctest::Approx(-g.half_radius_difference(y)).epsilon(1e-14));
    }
    CHECK(g.conicity_at_centre() == p.equivalent_conicity);
}

TEST_CASE("a rolling-radius difference table is interpolated by a smooth spline") {
    // Sampled from the default polynomial every 1 mm: the natural spline's error is O(h^4) inside.
    const int n = 31;
    Eigen::VectorXd y(n), dr(n);
    for (int i = 0; i < n; ++i) {
        y(i) = -0.015 + 0.001 * i;
        dr(i) = 2.0 * (0.15 + 1000.0 * y(i) * y(i)) * y(i);
    }
    const ContactGeometry g = ContactGeometry::table(y, dr);
    double inside = 0.0, anywhere = 0.0;
    for (double s = -0.015; s <= 0.015; s += 1.7e-4) {
        const double error = std::abs(g.half_radius_difference(s) - (0.15 + 1000.0 * s * s) * s);
        anywhere = std::max(anywhere, error);
        if (std::abs(s) <= 0.01) inside = std::max(inside, error);
    }
    // The values reach 3e-3 m. Inside, the spline's O(h^4) error is far below any contact-geometry
    // data; the natural end condition (rho'' = 0) costs accuracy over the last few knots only.
    CHECK(inside < 1e-8);
    CHECK(anywhere < 2e-7);
    CHECK(g.conicity_at_centre() == doctest::Approx(0.15).epsilon(1e-5));
    // Beyond the table the curve continues along its end tangent, without a jump.
    const double end = g.half_radius_difference(0.015);
    CHECK(g.half_radius_difference(0.015 + 1e-9) == doctest::Approx(end).epsilon(1e-9));
    const double slope = (g.half_radius_difference(0.017) - g.half_radius_difference(0.016)) / 0.001;
    CHECK(slope == doctest::Approx((g.half_radius_difference(0.019) - g.half_radius_difference(0.018)) / 0.001));
}

TEST_CASE("bad contact geometry is refused with the reason") {
    Eigen::VectorXd y(4), dr(4);
    y << -0.01, 0.0, 0.0, 0.01;
    dr << -0.003, 0.0, 0.0, 0.003;
    CHECK_THROWS_WITH_AS(ContactGeometry::table(y, dr), doctest::Contains("strictly increasing"), std::invalid_argument);
    CHECK_THROWS_AS(ContactGeometry::table(y.head(2), dr.head(2)), std::invalid_argument);
    CHECK_THROWS_AS(ContactGeometry::table(y, dr.head(3)), std::invalid_argument);
    CHECK_THROWS_AS(ContactGeometry::polynomial({}), std::invalid_argument);
    CHECK_THROWS_AS(ContactGeometry::polynomial({0.15, NAN}), std::invalid_argument);
}

TEST_CASE("Shen-Hedrick-Elkins: linear for small creep, mu N for large, smooth at beta = 3") {
    const double limit = 0.3 * 68650.0;
    // Small creep: F* = F (1 - beta / 3 + ...).
    CHECK(saturation_factor(1e-6 * limit, limit) == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(saturation_factor(0.0, limit) == 1.0);
    // Large creep: the saturated force is mu N.
    for (const double beta : {3.0, 4.0, 50.0, 1e6})
        CHECK(beta * limit * saturation_factor(beta * limit, limit) == doctest::Approx(limit).epsilon(1e-12));
    // F*(beta) rises monotonically up to mu N, with zero slope at beta = 3.
    double previous = 0.0;
    for (double beta = 0.01; beta <= 3.0; beta += 0.01) {
        const double f = beta * saturation_factor(beta * limit, limit);
        CHECK(f > previous);
        previous = f;
    }
    const double below = 2.999 * saturation_factor(2.999 * limit, limit);
    CHECK((1.0 - below) / 0.001 < 1e-5);
}

TEST_CASE("the flange is a dead-band spring") {
    CHECK(flange_force(0.009, 0.0091, 14.6e6) == 0.0);
    CHECK(flange_force(-0.0091, 0.0091, 14.6e6) == 0.0);
    CHECK(flange_force(0.0101, 0.0091, 14.6e6) == doctest::Approx(-14.6e6 * 0.001));
    CHECK(flange_force(-0.0101, 0.0091, 14.6e6) == doctest::Approx(14.6e6 * 0.001));
}
