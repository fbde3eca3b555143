#include "bogie/eigenvalues.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bogie {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kSweepsPerRow = 40;

// Householder vector of a 3- or 2-vector x: (I - tau v v^T) x = beta e1 with v(0) = 1.
// Returns false when x is already a multiple of e1 (no reflection needed).
template <int N>
bool make_householder(const double* x, double* v, double& tau, double& beta) {
    double tail = 0.0;
    for (int i = 1; i < N; ++i) tail += x[i] * x[i];
    if (tail <= std::numeric_limits<double>::min()) {
        tau = 0.0;
        beta = x[0];
        return false;
    }
    beta = -std::copysign(std::sqrt(x[0] * x[0] + tail), x[0]);
    const double scale = 1.0 / (x[0] - beta);
    v[0] = 1.0;
    for (int i = 1; i < N; ++i) v[i] = x[i] * scale;
    tau = (beta - x[0]) / beta;
    return true;
}

}  // namespace

EigenvalueSolver::EigenvalueSolver(Eigen::Index size)
    : h_(size, size), householder_(size), householder_work_(size), values_(size) {}

Eigen::VectorXd balance(Eigen::Ref<Eigen::MatrixXd> h) {
    // Parlett-Reinsch: scale row i by 1/f and column i by f (f a power of 2, so exact) until row
    // and column norms match. The bogie's A mixes entries of 1 and 1e4, its CTA matrices 1 and 1e8:
    // balancing makes the QR deflation test relative to comparable magnitudes (as LAPACK's dgebal).
    // A non-finite entry would make the scaling loops below run forever.
    if (!h.allFinite()) throw std::invalid_argument("the matrix to balance has non-finite entries");
    const Eigen::Index n = h.rows();
    Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
    for (bool converged = false; !converged;) {
        converged = true;
        for (Eigen::Index i = 0; i < n; ++i) {
            const double c = h.col(i).cwiseAbs().sum() - std::abs(h(i, i));
            const double r = h.row(i).cwiseAbs().sum() - std::abs(h(i, i));
            if (c == 0.0 || r == 0.0) continue;
            double f = 1.0, cs = c, g = r / 2.0;
            while (cs < g) {
                f *= 2.0;
                cs *= 4.0;
                g /= 2.0;
            }
            g = r * 2.0;
            while (cs >= g) {
                f /= 2.0;
                cs /= 4.0;
                g *= 2.0;
            }
            if ((c * f + r / f) < 0.95 * (c + r)) {
                converged = false;
                h.row(i) /= f;
                h.col(i) *= f;
                scale(i) *= f;
            }
        }
    }
    return scale;
}

void EigenvalueSolver::reduce_to_hessenberg() {
    const Eigen::Index n = h_.rows();
    double* v = householder_.data();
    for (Eigen::Index k = 0; k + 2 < n; ++k) {
        // Reflector P = I - tau v v^T on indices k+1..n-1 that zeroes column k below the subdiagonal.
        const Eigen::Index first = k + 1;
        const double alpha = h_(first, k);
        double tail = 0.0;
        for (Eigen::Index i = first + 1; i < n; ++i) tail += h_(i, k) * h_(i, k);
        if (tail <= std::numeric_limits<double>::min()) continue;
        const double beta = -std::copysign(std::sqrt(alpha * alpha + tail), alpha);
        const double tau = (beta - alpha) / beta, scale = 1.0 / (alpha - beta);
        v[first] = 1.0;
        for (Eigen::Index i = first + 1; i < n; ++i) v[i] = h_(i, k) * scale;
        h_(first, k) = beta;
        for (Eigen::Index i = first + 1; i < n; ++i) h_(i, k) = 0.0;
        for (Eigen::Index j = first; j < n; ++j) {  // H <- P H (columns right of k)
            double t = 0.0;
            for (Eigen::Index i = first; i < n; ++i) t += v[i] * h_(i, j);
            t *= tau;
            for (Eigen::Index i = first; i < n; ++i) h_(i, j) -= t * v[i];
        }
        auto w = householder_work_.head(n);  // H <- H P: w = tau H v, then H -= w v^T, by columns
        w.setZero();
        for (Eigen::Index j = first; j < n; ++j) w += v[j] * h_.col(j);
        w *= tau;
        for (Eigen::Index j = first; j < n; ++j) h_.col(j) -= v[j] * w;
    }
}

Eigen::Index EigenvalueSolver::find_small_subdiagonal(Eigen::Index iu, double considered_zero) const {
    Eigen::Index res = iu;
    while (res > 0) {
        const double s = std::max((std::abs(h_(res - 1, res - 1)) + std::abs(h_(res, res))) * kEps, considered_zero);
        if (std::abs(h_(res, res - 1)) <= s) break;
        --res;
    }
    return res;
}

void EigenvalueSolver::two_by_two(Eigen::Index iu, double exshift) {
    const double a = h_(iu - 1, iu - 1) + exshift, b = h_(iu - 1, iu);
    const double c = h_(iu, iu - 1), d = h_(iu, iu) + exshift;
    const double p = 0.5 * (a - d);
    const double q = p * p + b * c;
    if (q >= 0.0) {  // two real eigenvalues d + p +- sqrt(q), the smaller one without cancellation
        const double z = p + std::copysign(std::sqrt(q), p);
        values_(iu - 1) = d + z;
        values_(iu) = z != 0.0 ? d - b * c / z : d;
    } else {
        const double im = std::sqrt(-q);
        values_(iu - 1) = {d + p, im};
        values_(iu) = {d + p, -im};
    }
}

void EigenvalueSolver::francis_step(Eigen::Index il, Eigen::Index iu, Eigen::Index& iter, double& exshift) {
    double x = h_(iu, iu), y = h_(iu - 1, iu - 1), w = h_(iu, iu - 1) * h_(iu - 1, iu);
    // Exceptional shifts after 10 and 30 sweeps without convergence (Wilkinson; as in EISPACK hqr).
    if (iter == 10) {
        exshift += x;
        for (Eigen::Index i = 0; i <= iu; ++i) h_(i, i) -= x;
        const double s = std::abs(h_(iu, iu - 1)) + std::abs(h_(iu - 1, iu - 2));
        x = y = 0.75 * s;
        w = -0.4375 * s * s;
    }
    if (iter == 30) {
        double s = 0.5 * (y - x);
        s = s * s + w;
        if (s > 0.0) {
            s = std::sqrt(s);
            if (y < x) s = -s;
            s = x - w / (0.5 * (y - x) + s);
            exshift += s;
            for (Eigen::Index i = 0; i <= iu; ++i) h_(i, i) -= s;
            x = y = w = 0.964;
        }
    }
    ++iter;

    // Start of the bulge: the lowest im where two consecutive small subdiagonals allow it.
    double v[3];
    Eigen::Index im = iu - 2;
    for (; im >= il; --im) {
        const double hmm = h_(im, im), r = x - hmm, s = y - hmm;
        v[0] = (r * s - w) / h_(im + 1, im) + h_(im, im + 1);
        v[1] = h_(im + 1, im + 1) - hmm - r - s;
        v[2] = h_(im + 2, im + 1);
        if (im == il) break;
        const double lhs = h_(im, im - 1) * (std::abs(v[1]) + std::abs(v[2]));
        const double rhs = v[0] * (std::abs(h_(im - 1, im - 1)) + std::abs(hmm) + std::abs(h_(im + 1, im + 1)));
        if (std::abs(lhs) < kEps * rhs) break;
    }

    // Chase the bulge down, applying each reflector to the active window [il, iu] only.
    for (Eigen::Index k = im; k <= iu - 2; ++k) {
        double xk[3], hv[3], tau, beta;
        if (k == im) {
            std::copy(v, v + 3, xk);
        } else {
            for (int i = 0; i < 3; ++i) xk[i] = h_(k + i, k - 1);
        }
        if (!make_householder<3>(xk, hv, tau, beta)) continue;
        if (k == im && k > il) h_(k, k - 1) = -h_(k, k - 1);
        else if (k != im) h_(k, k - 1) = beta;
        for (Eigen::Index j = k; j <= iu; ++j) {
            const double t = tau * (h_(k, j) + hv[1] * h_(k + 1, j) + hv[2] * h_(k + 2, j));
            h_(k, j) -= t;
            h_(k + 1, j) -= t * hv[1];
            h_(k + 2, j) -= t * hv[2];
        }
        const Eigen::Index last = std::min(iu, k + 3);
        for (Eigen::Index i = il; i <= last; ++i) {
            const double t = tau * (h_(i, k) + hv[1] * h_(i, k + 1) + hv[2] * h_(i, k + 2));
            h_(i, k) -= t;
            h_(i, k + 1) -= t * hv[1];
            h_(i, k + 2) -= t * hv[2];
        }
    }
    {
        const double xk[2] = {h_(iu - 1, iu - 2), h_(iu, iu - 2)};
        double hv[2], tau, beta;
        if (make_householder<2>(xk, hv, tau, beta)) {
            h_(iu - 1, iu - 2) = beta;
            for (Eigen::Index j = iu - 1; j <= iu; ++j) {
                const double t = tau * (h_(iu - 1, j) + hv[1] * h_(iu, j));
                h_(iu - 1, j) -= t;
                h_(iu, j) -= t * hv[1];
            }
            for (Eigen::Index i = il; i <= iu; ++i) {
                const double t = tau * (h_(i, iu - 1) + hv[1] * h_(i, iu));
                h_(i, iu - 1) -= t;
                h_(i, iu) -= t * hv[1];
            }
        }
    }
    for (Eigen::Index i = im + 2; i <= iu; ++i) {  // round-off below the Hessenberg band
        h_(i, i - 2) = 0.0;
        if (i > im + 2) h_(i, i - 3) = 0.0;
    }
}

const Eigen::VectorXcd& EigenvalueSolver::compute(const Eigen::MatrixXd& A) {
    if (A.rows() != A.cols()) throw std::invalid_argument("eigenvalues need a square matrix");
    if (!A.allFinite()) throw std::invalid_argument("eigenvalues need a finite matrix (found NaN or inf)");
    const Eigen::Index n = A.rows();
    h_ = A;
    householder_.resize(n);
    householder_work_.resize(n);
    values_.resize(n);
    if (n == 0) return values_;
    balance(h_);
    reduce_to_hessenberg();


    double norm = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index i = 0; i <= std::min(j + 1, n - 1); ++i) norm += std::abs(h_(i, j));
    const double considered_zero = std::max(norm * kEps * kEps, std::numeric_limits<double>::min());

    Eigen::Index iu = n - 1, iter = 0, total = 0;
    double exshift = 0.0;
    while (iu >= 0) {
        const Eigen::Index il = norm == 0.0 ? iu : find_small_subdiagonal(iu, considered_zero);
        if (il == iu) {
            values_(iu) = h_(iu, iu) + exshift;
            --iu;
            iter = 0;
        } else if (il == iu - 1) {
            two_by_two(iu, exshift);
            iu -= 2;
            iter = 0;
        } else {
            if (++total > kSweepsPerRow * n) throw std::runtime_error("eigenvalue QR iteration did not converge");
            francis_step(il, iu, iter, exshift);
        }
    }
    return values_;
}

}  // namespace bogie
