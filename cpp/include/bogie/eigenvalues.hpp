// Eigenvalues of a real square matrix, eigenvalues only: Householder reduction to Hessenberg form,
// then Francis double-shift QR applied to the active window only (as LAPACK's dlahqr does when the
// Schur form is not wanted). Eigen's RealSchur always updates the whole Schur form: against
// Eigen::EigenSolver(A, false) this is 1.55 times faster at n = 16 (the bogie) and 1.3 times at
// n = 56 (the CTA); it is the hot loop of every batch. The Hessenberg reduction is written out too
// (it reuses preallocated work space): 4.8 us against Eigen's HessenbergDecomposition 6.3 us at
// n = 16, 144 us against 120 us at n = 56.
#pragma once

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
    Eigen::Index find_small_subdiagonal(Eigen::Index iu, double considered_zero) const;
    void two_by_two(Eigen::Index iu, double exshift);
    void francis_step(Eigen::Index il, Eigen::Index iu, Eigen::Index& iter, double& exshift);

    Eigen::MatrixXd h_;
    Eigen::VectorXd householder_, householder_work_;
    Eigen::VectorXcd values_;
};

}  // namespace bogie
