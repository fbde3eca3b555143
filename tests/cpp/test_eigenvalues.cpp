#include <doctest/doctest.h>

#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include "bogie/eigenvalues.hpp"
#include "bogie/model.hpp"
#include "bogie/parameters.hpp"
#include "bogie/stability.hpp"
#include "helpers.hpp"

using namespace bogie;

namespace {
// Eigen's full real Schur solver: an independent reference for the eigenvalues-only QR.
Eigen::VectorXcd reference(const Eigen::MatrixXd& A) { return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues(); }

void check_against_reference(const Eigen::MatrixXd& A, double tolerance) {
    EigenvalueSolver solver(A.rows());
    const Eigen::VectorXcd ours = solver.compute(A);
    REQUIRE(ours.size() == A.rows());
    CHECK(bogie_test::spectral_distance(ours, reference(A)) <= tolerance);
    CHECK(bogie_test::spectral_distance(reference(A), ours) <= tolerance);
}
}  // namespace

TEST_CASE("eigenvalues of random dense matrices of every size up to 24 match Eigen's solver") {
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    for (int n = 1; n <= 24; ++n) {
        for (int trial = 0; trial < 20; ++trial) {
            Eigen::MatrixXd A(n, n);
            for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = normal(rng);
            check_against_reference(A, 1e-10);
        }
    }
}

TEST_CASE("eigenvalues of the bogie's closed loops, badly scaled, match Eigen's solver") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> gain(-1e5, 1e5);
    BogieParameters p;
    p.yaw_damper_fault = true;
    for (const double speed : {5.0, 97.0, 170.0}) {
        const StateSpace ss = state_space(p, speed, Configuration::with_oscillators);
        for (int trial = 0; trial < 50; ++trial) {
            const Eigen::Vector4d k(gain(rng), gain(rng), gain(rng), gain(rng));
            check_against_reference(closed_loop(ss, p, k), 1e-9);
        }
    }
}

TEST_CASE("structured matrices: zero, diagonal, triangular, Jordan block, rotation, companion") {
    EigenvalueSolver solver;
    CHECK(solver.compute(Eigen::MatrixXd::Zero(5, 5)).cwiseAbs().maxCoeff() == 0.0);
    Eigen::MatrixXd D = Eigen::VectorXd::LinSpaced(6, -3.0, 2.0).asDiagonal();
    check_against_reference(D, 1e-14);
    Eigen::MatrixXd U = Eigen::MatrixXd::Random(7, 7).triangularView<Eigen::Upper>();
    check_against_reference(U, 1e-12);
    Eigen::MatrixXd J = Eigen::MatrixXd::Identity(4, 4) * 2.0;
    J(0, 1) = J(1, 2) = J(2, 3) = 1.0;  // defective: errors of order eps^(1/4)
    for (int i = 0; i < 4; ++i) CHECK(std::abs(solver.compute(J)(i) - 2.0) <= 1e-3);
    Eigen::MatrixXd R(2, 2);
    R << 0.0, -3.0, 3.0, 0.0;
    const Eigen::VectorXcd rot = solver.compute(R);
    CHECK(std::abs(bogie_test::nearest(rot, {0.0, 3.0}) - std::complex<double>(0.0, 3.0)) <= 1e-14);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(5, 5);  // roots 1..5
    const double coefficients[5] = {-120.0, 274.0, -225.0, 85.0, -15.0};
    for (int i = 0; i < 4; ++i) C(i + 1, i) = 1.0;
    for (int i = 0; i < 5; ++i) C(i, 4) = -coefficients[i];
    const Eigen::VectorXcd roots = solver.compute(C);
    for (int r = 1; r <= 5; ++r) CHECK(std::abs(bogie_test::nearest(roots, {double(r), 0.0}) - double(r)) <= 1e-8);
}

TEST_CASE("cyclic permutations need the exceptional shifts: their eigenvalues are the roots of unity") {
    // The standard Francis shift stalls on a cyclic permutation (all |lambda| = 1, no deflation):
    // only the exceptional shifts after 10 and 30 iterations make QR converge.
    EigenvalueSolver solver;
    for (int n = 3; n <= 12; ++n) {
        Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
        for (int i = 0; i < n; ++i) P((i + 1) % n, i) = 1.0;
        const Eigen::VectorXcd values = solver.compute(P);
        for (int k = 0; k < n; ++k) {
            const std::complex<double> root = std::polar(1.0, 2.0 * kPi * k / n);
            CHECK(std::abs(bogie_test::nearest(values, root) - root) <= 1e-12);
        }
    }
}

TEST_CASE("bad matrices are refused") {
    EigenvalueSolver solver;
    CHECK_THROWS_AS(solver.compute(Eigen::MatrixXd::Zero(3, 4)), std::invalid_argument);
    Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
    A(1, 2) = std::nan("");
    CHECK_THROWS_AS(solver.compute(A), std::invalid_argument);
    // An infinite entry once made the balancing loop run forever (modes() balances first).
    Eigen::MatrixXd B(2, 2);
    B << 1.0, 1.0, std::numeric_limits<double>::infinity(), 1.0;
    CHECK_THROWS_AS(balance(B), std::invalid_argument);
    CHECK_THROWS_AS(modes(B), std::invalid_argument);
}

namespace {
// The four-lane solver's eigenvalues of each matrix, against the one-matrix solver's: equal to the bit.
void check_lanes_equal_one_at_a_time(const std::vector<Eigen::MatrixXd>& group) {
    EigenvalueSolver one;
    EigenvalueSolver4 four;
    const Eigen::MatrixXd* lanes[EigenvalueSolver4::kLanes];
    for (size_t l = 0; l < group.size(); ++l) lanes[l] = &group[l];
    four.compute(lanes, static_cast<int>(group.size()));
    for (size_t l = 0; l < group.size(); ++l) {
        REQUIRE_FALSE(four.failed(static_cast<int>(l)));
        const Eigen::VectorXcd alone = one.compute(group[l]);
        const Eigen::VectorXcd& lane = four.values(static_cast<int>(l));
        REQUIRE(lane.size() == alone.size());
        for (Eigen::Index i = 0; i < alone.size(); ++i) {  // bit patterns: the sign of a zero too
            CHECK(std::memcmp(&lane(i), &alone(i), sizeof(std::complex<double>)) == 0);
        }
    }
}
}  // namespace

TEST_CASE("four matrices in lockstep give each one's eigenvalues to the bit, whatever the others") {
    // Lanes whose windows, deflations and exceptional shifts differ: random dense matrices of every
    // size up to 24 (one to four lanes used), the bogie's closed loops, a CTA matrix's structure
    // (exact zeros, entries of 1 to 1e5), and cyclic permutations (exceptional shifts) beside others.
    std::mt19937 rng(11);
    std::normal_distribution<double> normal;
    for (int n = 1; n <= 24; ++n) {
        for (int count = 1; count <= EigenvalueSolver4::kLanes; ++count) {
            std::vector<Eigen::MatrixXd> group;
            for (int l = 0; l < count; ++l) {
                Eigen::MatrixXd A(n, n);
                for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = normal(rng);
                group.push_back(A);
            }
            check_lanes_equal_one_at_a_time(group);
        }
    }
    std::uniform_real_distribution<double> gain(-1e5, 1e5);
    BogieParameters p;
    p.yaw_damper_fault = true;
    const StateSpace ss = state_space(p, 350.0, Configuration::with_oscillators);
    for (int trial = 0; trial < 25; ++trial) {
        std::vector<Eigen::MatrixXd> group;
        for (int l = 0; l < EigenvalueSolver4::kLanes; ++l)
            group.push_back(closed_loop(ss, p, Eigen::Vector4d(gain(rng), gain(rng), gain(rng), gain(rng))));
        check_lanes_equal_one_at_a_time(group);
    }
    for (int n = 3; n <= 12; ++n) {
        Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n), S = Eigen::MatrixXd::Zero(n, n);
        for (int i = 0; i < n; ++i) P((i + 1) % n, i) = 1.0;
        for (int i = 0; i + 1 < n; ++i) S(i, i + 1) = 1e5 * normal(rng), S(i + 1, i) = normal(rng);
        Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
        for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] = normal(rng);
        check_lanes_equal_one_at_a_time({P, S, D, P.transpose()});
    }
    // A column the Hessenberg reduction skips (its entries below 1.5e-154) leaves them below the
    // band: another lane's sweep must not clean them up (the review's case; t = 1e-170).
    {
        const double t = 1e-170;
        Eigen::MatrixXd A(6, 6);
        A << 0, 0, 0, 0, 0, 0, 1e-8, 0, 0, -.429422, .213561, .996228, -t, 1e-11, 0, -.952626, 0, -.554459,
            t, 0, 0, 0, -.470017, -1.20213, -t, t, 0, .984792, -.867065, -.857432, 0, 0, 0, .423421, .640574, -1.72409;
        for (int trial = 0; trial < 20; ++trial) {
            Eigen::MatrixXd D(6, 6);
            for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] = normal(rng);
            check_lanes_equal_one_at_a_time({A, D, A, D});
        }
    }
    // A lane whose Hessenberg column is skipped while another lane reflects must keep a -0.0 entry:
    // here the next column's alpha, whose sign steers its reflector (copysign). Without the +0.0 of
    // zero_for, 1970 of 2000 such cases differed.
    for (int trial = 0; trial < 200; ++trial) {
        const int n = 4 + trial % 8;
        Eigen::MatrixXd A(n, n), B(n, n);
        for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = normal(rng), B.data()[i] = normal(rng);
        for (int i = 2; i < n; ++i) A(i, 0) = 0.0;  // column 0: no reflector in A's lane
        A(1, 1) = -std::abs(A(1, 1));               // there t = 0 * h(1, 1) = -0.0
        A(2, 1) = -0.0;
        check_lanes_equal_one_at_a_time({A, B, B, A});
    }
}
