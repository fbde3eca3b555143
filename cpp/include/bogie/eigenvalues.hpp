// Eigenvalues of a real square matrix, eigenvalues only: balancing, Householder reduction to
// Hessenberg form, then Francis double-shift QR applied to the active window only (as LAPACK's
// dlahqr does when the Schur form is not wanted). Eigen's RealSchur always updates the whole Schur
// form: against Eigen::EigenSolver(A, false) this is 1.55 times faster at n = 16 (the bogie) and 1.3
// times at n = 56 (the CTA); it is the hot loop of every batch. The Hessenberg reduction is written
// out too (it reuses preallocated work space).
//
// EigenvalueSolver4 runs the same algorithm on four matrices of one size in lockstep, each in one
// lane of every entry (entries interleaved), so that the reflectors' loops run over four lanes:
// 1.15 times the throughput at n = 16 (13.7 against 15.7 us a matrix). Every reflector is applied to all
// four lanes, as the identity where a lane has nothing to do (its window elsewhere, or done). A
// lane's arithmetic is the one-matrix solver's (the same reflectors, chase_reflector; no contraction
// into FMA: see CMakeLists.txt; the last 2 x 2 reflector is applied as a 3 x 3 one with v2 = 0, which
// can flip the sign of a zero entry), so its eigenvalues are the same to the last bit (unit tests).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Dense>

namespace bogie {

// Balances h in place, h <- S^-1 h S with S = diag(returned scale), powers of 2 (exact): the
// eigenvalues are unchanged and an eigenvector v of the balanced matrix is S v for the original.
Eigen::VectorXd balance(Eigen::Ref<Eigen::MatrixXd> h);

class EigenvalueSolver {
public:
    explicit EigenvalueSolver(Eigen::Index size = 0);

    // Eigenvalues of A (any order; complex pairs adjacent). Throws std::runtime_error if the QR
    // iteration does not converge in 40 sweeps per row, or if A is not square or not finite.
    const Eigen::VectorXcd& compute(const Eigen::MatrixXd& A);

private:
    void reduce_to_hessenberg();
    void francis_step(Eigen::Index il, Eigen::Index iu, Eigen::Index im, const double* bulge);

    Eigen::MatrixXd h_;
    Eigen::VectorXd householder_, householder_work_;
    Eigen::VectorXcd values_;
};

class EigenvalueSolver4 {
public:
    static constexpr int kLanes = 4;

    // Eigenvalues of matrices[0 .. count) (count in 1..4, one size, square, finite: the callers'
    // batches build them so); values(l) is valid unless failed(l), a QR that did not converge (the
    // one-matrix solver then throws for that matrix, with its message).
    void compute(const Eigen::MatrixXd* const* matrices, int count);
    const Eigen::VectorXcd& values(int lane) const { return values_[lane]; }
    bool failed(int lane) const { return failed_[lane]; }

private:
    double& at(Eigen::Index i, Eigen::Index j, int lane) { return h_[(i + j * ld_) * kLanes + lane]; }
    // One lane's entries as one matrix's, h(i, j), for the bookkeeping both solvers share.
    auto lane_of(int lane) {
        return [this, lane](Eigen::Index i, Eigen::Index j) -> double& { return at(i, j, lane); };
    }
    void reduce_to_hessenberg();
    void iterate();
    void sweep();

    Eigen::Index n_ = 0, ld_ = 1;  // ld_ = n + 1: a zero row and column below and right of every matrix
    int count_ = 0;
    std::vector<double> h_, householder_, work_;  // entry (i, j) of lane l at (i + j ld) kLanes + l
    Eigen::MatrixXd balanced_;
    std::array<Eigen::VectorXcd, kLanes> values_;
    std::array<bool, kLanes> failed_{}, sweeping_{};
    std::array<Eigen::Index, kLanes> il_{}, iu_{}, im_{}, iter_{}, total_{};
    std::array<double, kLanes> exshift_{}, considered_zero_{}, norm_{};
    std::array<std::array<double, 3>, kLanes> bulge_{};  // the first column of the shift polynomial at im
};

}  // namespace bogie
