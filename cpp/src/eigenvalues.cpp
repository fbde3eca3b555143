#include "bogie/eigenvalues.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bogie {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kSweepsPerRow = 40;

// Householder vector of a 3-vector x (a 2-vector: x[2] = 0): (I - tau v v^T) x = beta e1 with
// v(0) = 1. Returns false when x is already a multiple of e1 (no reflection needed).
template <int N>
#if defined(__GNUC__)
__attribute__((always_inline))  // in the sweeps' innermost loops: a call costs a quarter of the QR
#endif
inline bool make_householder(const double* x, double* v, double& tau, double& beta) {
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

// The QR's bookkeeping between sweeps, shared by both solvers: h(i, j) is one matrix's entry.

// Deflates the eigenvalues that have converged at the bottom of rows 0..iu (into values, with the
// exceptional shifts' total exshift added back); returns the top il of the window [il, iu] that needs
// a sweep, or -1 when every eigenvalue is found.
template <class H>
Eigen::Index deflate(H h, Eigen::Index& iu, Eigen::Index& iter, double exshift, double norm, double considered_zero,
                     Eigen::VectorXcd& values) {
    while (iu >= 0) {
        Eigen::Index il = iu;
        while (norm != 0.0 && il > 0) {  // the lowest negligible subdiagonal at or above iu
            const double s = std::max((std::abs(h(il - 1, il - 1)) + std::abs(h(il, il))) * kEps, considered_zero);
            if (std::abs(h(il, il - 1)) <= s) break;
            --il;
        }
        // The split made for good (as LAPACK's dlahqr): the relative test could fail later, merging
        // the window with rows above whose columns in it the sweeps have left out.
        if (il > 0) h(il, il - 1) = 0.0;
        if (il == iu) {
            values(iu) = h(iu, iu) + exshift;
            --iu;
            iter = 0;
        } else if (il == iu - 1) {
            const double a = h(iu - 1, iu - 1) + exshift, b = h(iu - 1, iu);
            const double c = h(iu, iu - 1), d = h(iu, iu) + exshift;
            const double p = 0.5 * (a - d);
            const double q = p * p + b * c;
            if (q >= 0.0) {  // two real eigenvalues d + p +- sqrt(q), the smaller one without cancellation
                const double z = p + std::copysign(std::sqrt(q), p);
                values(iu - 1) = d + z;
                values(iu) = z != 0.0 ? d - b * c / z : d;
            } else {
                const double im = std::sqrt(-q);
                values(iu - 1) = {d + p, im};
                values(iu) = {d + p, -im};
            }
            iu -= 2;
            iter = 0;
        } else {
            return il;
        }
    }
    return -1;
}

// The shifts of the next sweep on [il, iu] (exceptional after 10 and 30 sweeps without convergence,
// Wilkinson's, as in EISPACK's hqr, adding to exshift) and where its bulge starts: returns im, with
// the first column of the shift polynomial there in bulge.
template <class H>
Eigen::Index start_sweep(H h, Eigen::Index il, Eigen::Index iu, Eigen::Index& iter, double& exshift, double* bulge) {
    double x = h(iu, iu), y = h(iu - 1, iu - 1), w = h(iu, iu - 1) * h(iu - 1, iu);
    if (iter == 10) {
        exshift += x;
        for (Eigen::Index i = 0; i <= iu; ++i) h(i, i) -= x;
        const double s = std::abs(h(iu, iu - 1)) + std::abs(h(iu - 1, iu - 2));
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
            for (Eigen::Index i = 0; i <= iu; ++i) h(i, i) -= s;
            x = y = w = 0.964;
        }
    }
    ++iter;
    // The lowest im where two consecutive small subdiagonals allow the bulge to start.
    Eigen::Index im = iu - 2;
    for (; im >= il; --im) {
        const double hmm = h(im, im), r = x - hmm, s = y - hmm;
        bulge[0] = (r * s - w) / h(im + 1, im) + h(im, im + 1);
        bulge[1] = h(im + 1, im + 1) - hmm - r - s;
        bulge[2] = h(im + 2, im + 1);
        if (im == il) break;
        const double lhs = h(im, im - 1) * (std::abs(bulge[1]) + std::abs(bulge[2]));
        const double rhs = bulge[0] * (std::abs(h(im - 1, im - 1)) + std::abs(hmm) + std::abs(h(im + 1, im + 1)));
        if (std::abs(lhs) < kEps * rhs) break;
    }
    return im;
}

// The norm of the Hessenberg matrix's band and the deflation's absolute floor.
template <class H>
double band_norm(H h, Eigen::Index n) {
    double norm = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index i = 0; i <= std::min(j + 1, n - 1); ++i) norm += std::abs(h(i, j));
    return norm;
}
double considered_zero(double norm) { return std::max(norm * kEps * kEps, std::numeric_limits<double>::min()); }

// The reflectors' loops over the lanes of EigenvalueSolver4 (L = 4; the inner loops over the lanes
// vectorise).

// A lane whose reflector is the identity must keep its entries to the bit: h - t with t = 0 * x = -0.0
// would turn a -0.0 into +0.0, and the sign of a zero steers the next reflector (copysign). So its
// t gets + 0.0 (t = +0.0, and h - +0.0 = h for every h), a reflecting lane's t gets + -0.0 (no change
// at all): a select would keep the loops from vectorising.
inline double zero_for(bool reflect) { return reflect ? -0.0 : 0.0; }

// P = I - tau v v^T, v = (1, v1, v2) per lane (the identity where not reflect_in), applied to count
// triples of entries: the e-th at entry first + e stride, its three entries step apart (rows k..k+2
// of columns k.., from the left: first (k, k), stride ld, step 1; columns k..k+2 of rows i.., from the
// right: first (i, k), stride 1, step ld). Entries are numbered i + j ld.
template <int L>
void apply_reflector(double* __restrict h, Eigen::Index first, Eigen::Index stride, Eigen::Index step,
                     Eigen::Index count, const bool* reflect_in, const double* tau_in, const double* v1_in,
                     const double* v2_in) {
    double tau[L], v1[L], v2[L], zero[L];
    for (int l = 0; l < L; ++l) tau[l] = tau_in[l], v1[l] = v1_in[l], v2[l] = v2_in[l], zero[l] = zero_for(reflect_in[l]);
    for (Eigen::Index e = 0; e < count; ++e) {
        double* a = h + (first + e * stride) * L;
        double* b = a + step * L;
        double* c = b + step * L;
        for (int l = 0; l < L; ++l) {
            const double t = tau[l] * (a[l] + v1[l] * b[l] + v2[l] * c[l]) + zero[l];
            a[l] -= t;
            b[l] -= t * v1[l];
            c[l] -= t * v2[l];
        }
    }
}

// The Hessenberg step's two-sided update with the reflector (tau, v on rows first..n-1):
// H <- P H on columns first..n-1, then H <- H P (w = tau H v, H -= w v^T) on all n rows.
template <int L>
void reflect_both_sides(double* __restrict h, Eigen::Index ld, Eigen::Index n, Eigen::Index first,
                                          const double* __restrict v, const bool* reflect_in, const double* tau_in,
                                          double* __restrict w) {
    double tau[L], zero[L];
    for (int l = 0; l < L; ++l) tau[l] = tau_in[l], zero[l] = zero_for(reflect_in[l]);
    for (Eigen::Index j = first; j < n; ++j) {
        double t[L] = {};
        for (Eigen::Index i = first; i < n; ++i)
            for (int l = 0; l < L; ++l) t[l] += v[i * L + l] * h[(i + j * ld) * L + l];
        for (int l = 0; l < L; ++l) t[l] = t[l] * tau[l] + zero[l];
        for (Eigen::Index i = first; i < n; ++i)
            for (int l = 0; l < L; ++l) h[(i + j * ld) * L + l] -= t[l] * v[i * L + l];
    }
    for (Eigen::Index i = 0; i < n * L; ++i) w[i] = 0.0;
    for (Eigen::Index j = first; j < n; ++j)
        for (Eigen::Index i = 0; i < n; ++i)
            for (int l = 0; l < L; ++l) w[i * L + l] += v[j * L + l] * h[(i + j * ld) * L + l];
    for (Eigen::Index i = 0; i < n; ++i)
        for (int l = 0; l < L; ++l) w[i * L + l] = w[i * L + l] * tau[l] + zero[l];
    for (Eigen::Index j = first; j < n; ++j)
        for (Eigen::Index i = 0; i < n; ++i)
            for (int l = 0; l < L; ++l) h[(i + j * ld) * L + l] -= v[j * L + l] * w[i * L + l];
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

// One Francis double-shift sweep on the window [il, iu]: the bulge from im chased down, each
// reflector applied to the window only.
void EigenvalueSolver::francis_step(Eigen::Index il, Eigen::Index iu, Eigen::Index im, const double* bulge) {
    for (Eigen::Index k = im; k <= iu - 2; ++k) {
        double xk[3], hv[3], tau, beta;
        if (k == im) {
            std::copy(bulge, bulge + 3, xk);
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
    const auto h = [this](Eigen::Index i, Eigen::Index j) -> double& { return h_(i, j); };
    const double norm = band_norm(h, n), floor = considered_zero(norm);
    Eigen::Index iu = n - 1, iter = 0, total = 0;
    double exshift = 0.0, bulge[3];
    for (Eigen::Index il; (il = deflate(h, iu, iter, exshift, norm, floor, values_)) >= 0;) {
        if (++total > kSweepsPerRow * n) throw std::runtime_error("eigenvalue QR iteration did not converge");
        const Eigen::Index im = start_sweep(h, il, iu, iter, exshift, bulge);
        francis_step(il, iu, im, bulge);
    }
    return values_;
}

void EigenvalueSolver4::compute(const Eigen::MatrixXd* const* matrices, int count) {
    constexpr int L = kLanes;
    n_ = matrices[0]->rows();
    ld_ = n_ + 1;
    count_ = count;
    h_.assign(ld_ * ld_ * L, 0.0);
    householder_.assign(ld_ * L, 0.0);
    work_.assign(ld_ * L, 0.0);
    for (int lane = 0; lane < count; ++lane) {
        balanced_ = *matrices[lane];
        balance(balanced_);
        for (Eigen::Index j = 0; j < n_; ++j)
            for (Eigen::Index i = 0; i < n_; ++i) at(i, j, lane) = balanced_(i, j);
        values_[lane].resize(n_);
        failed_[lane] = false;
    }
    if (n_ == 0) return;
    reduce_to_hessenberg();
    iterate();
}

void EigenvalueSolver4::reduce_to_hessenberg() {
    constexpr int L = kLanes;
    const Eigen::Index n = n_;
    double* v = householder_.data();
    for (Eigen::Index k = 0; k + 2 < n; ++k) {
        // Reflector P = I - tau v v^T on indices k+1..n-1 that zeroes column k below the subdiagonal,
        // one per lane (the identity where the column is zero already).
        const Eigen::Index first = k + 1;
        double tau[L] = {};
        bool reflect[L] = {}, any = false;
        for (int lane = 0; lane < count_; ++lane) {
            const double alpha = at(first, k, lane);
            double tail = 0.0;
            for (Eigen::Index i = first + 1; i < n; ++i) tail += at(i, k, lane) * at(i, k, lane);
            v[first * L + lane] = 1.0;
            if (tail <= std::numeric_limits<double>::min()) {
                for (Eigen::Index i = first + 1; i < n; ++i) v[i * L + lane] = 0.0;
                continue;
            }
            any = reflect[lane] = true;
            const double beta = -std::copysign(std::sqrt(alpha * alpha + tail), alpha);
            const double scale = 1.0 / (alpha - beta);
            tau[lane] = (beta - alpha) / beta;
            for (Eigen::Index i = first + 1; i < n; ++i) v[i * L + lane] = at(i, k, lane) * scale;
            at(first, k, lane) = beta;
            for (Eigen::Index i = first + 1; i < n; ++i) at(i, k, lane) = 0.0;
        }
        if (any) reflect_both_sides<L>(h_.data(), ld_, n, first, v, reflect, tau, work_.data());
    }
}

// One Francis double-shift sweep of every sweeping lane: the bulge chased down each lane's window,
// each reflector applied to the window. A lane's reflector at k is the identity outside its own
// [im, iu - 1]; the loops run over the union of the windows, and what a lane's own reflector does
// there beyond its window touches only entries it never reads again (its deflated rows below the
// window, the blocks above and to the right of it: eigenvalues only; the splits are final, see
// deflate). The clean-up below the band keeps to each lane's own range: below-band entries left by
// a skipped Hessenberg column (at most 1.5e-154) may lie in another lane's window. The last
// reflector of a window, at iu - 1, is the 2 x 2 one, as a 3 x 3 one with v2 = 0: the same
// arithmetic but that an entry's zero may come out with the other sign (no eigenvalue is affected).
void EigenvalueSolver4::sweep() {
    constexpr int L = kLanes;
    Eigen::Index k_low = n_, k_high = -1, i_low = n_, j_high = -1;
    for (int lane = 0; lane < count_; ++lane) {
        if (!sweeping_[lane]) continue;
        k_low = std::min(k_low, im_[lane]);
        k_high = std::max(k_high, iu_[lane] - 1);
        i_low = std::min(i_low, il_[lane]);
        j_high = std::max(j_high, iu_[lane]);
    }
    for (Eigen::Index k = k_low; k <= k_high; ++k) {
        double tau[L] = {}, v1[L] = {}, v2[L] = {};
        bool reflect[L] = {};
        for (int lane = 0; lane < count_; ++lane) {
            if (!sweeping_[lane] || k < im_[lane] || k > iu_[lane] - 1) continue;
            double x[3], hv[3], t, beta;
            if (k == im_[lane]) {
                std::copy(bulge_[lane].begin(), bulge_[lane].end(), x);
            } else {
                x[0] = at(k, k - 1, lane);
                x[1] = at(k + 1, k - 1, lane);
                x[2] = k == iu_[lane] - 1 ? 0.0 : at(k + 2, k - 1, lane);
            }
            if (!make_householder<3>(x, hv, t, beta)) continue;
            if (k == im_[lane] && k > il_[lane]) at(k, k - 1, lane) = -at(k, k - 1, lane);
            else if (k != im_[lane]) at(k, k - 1, lane) = beta;
            reflect[lane] = true;
            tau[lane] = t;
            v1[lane] = hv[1];
            v2[lane] = hv[2];
        }
        apply_reflector<L>(h_.data(), k + k * ld_, ld_, 1, j_high - k + 1, reflect, tau, v1, v2);
        apply_reflector<L>(h_.data(), i_low + k * ld_, 1, ld_, std::min(j_high, k + 3) - i_low + 1, reflect, tau, v1,
                           v2);
    }
    for (int lane = 0; lane < count_; ++lane) {  // round-off below the Hessenberg band, each lane's own
        if (!sweeping_[lane]) continue;
        for (Eigen::Index i = im_[lane] + 2; i <= iu_[lane]; ++i) {
            at(i, i - 2, lane) = 0.0;
            if (i > im_[lane] + 2) at(i, i - 3, lane) = 0.0;
        }
    }
}

void EigenvalueSolver4::iterate() {
    for (int lane = 0; lane < count_; ++lane) {
        const auto h = [this, lane](Eigen::Index i, Eigen::Index j) -> double& { return at(i, j, lane); };
        norm_[lane] = band_norm(h, n_);
        considered_zero_[lane] = considered_zero(norm_[lane]);
        iu_[lane] = n_ - 1;
        iter_[lane] = total_[lane] = 0;
        exshift_[lane] = 0.0;
    }
    for (bool any = true; any;) {
        any = false;
        for (int lane = 0; lane < count_; ++lane) {
            const auto h = [this, lane](Eigen::Index i, Eigen::Index j) -> double& { return at(i, j, lane); };
            sweeping_[lane] = false;
            if (failed_[lane] || iu_[lane] < 0) continue;
            il_[lane] = deflate(h, iu_[lane], iter_[lane], exshift_[lane], norm_[lane], considered_zero_[lane],
                                values_[lane]);
            if (il_[lane] < 0) continue;
            if (++total_[lane] > kSweepsPerRow * n_) {
                failed_[lane] = true;
                continue;
            }
            im_[lane] = start_sweep(h, il_[lane], iu_[lane], iter_[lane], exshift_[lane], bulge_[lane].data());
            sweeping_[lane] = any = true;
        }
        if (any) sweep();
    }
}

}  // namespace bogie
