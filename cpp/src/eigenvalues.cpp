#include "bogie/eigenvalues.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bogie {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kSweepsPerRow = 40;

// The reflectors are made in the sweeps' innermost loops: a call there cost a quarter of the QR.
#if defined(__GNUC__)
#define BOGIE_ALWAYS_INLINE __attribute__((always_inline))
#else
#define BOGIE_ALWAYS_INLINE
#endif

// The reflector P = I - tau v v^T, v = (1, x_tail / (alpha - beta)), with P (alpha, x_tail) = beta e1,
// from alpha and tail = |x_tail|^2; false when x is already a multiple of e1 (no reflection).
BOGIE_ALWAYS_INLINE inline bool householder(double alpha, double tail, double& beta, double& tau, double& scale) {
    if (tail <= std::numeric_limits<double>::min()) return false;
    beta = -std::copysign(std::sqrt(alpha * alpha + tail), alpha);
    tau = (beta - alpha) / beta;
    scale = 1.0 / (alpha - beta);
    return true;
}

// The reflector of a QR sweep at k in the window [il, iu] whose bulge starts at im (first column of
// the shift polynomial there: bulge): on rows k..k+2, from the bulge at im, else from column k - 1
// (rows k..k+1 at the window's last k = iu - 1: v2 = 0), with the subdiagonal entry set as the chase
// leaves it. False where there is nothing to reflect. h(i, j) is the matrix's entry.
template <class H>
BOGIE_ALWAYS_INLINE inline bool chase_reflector(H h, Eigen::Index k, Eigen::Index il, Eigen::Index iu, Eigen::Index im, const double* bulge,
                            double& tau, double& v1, double& v2) {
    const bool last = k == iu - 1;
    const double x0 = k == im ? bulge[0] : h(k, k - 1), x1 = k == im ? bulge[1] : h(k + 1, k - 1);
    const double x2 = last ? 0.0 : k == im ? bulge[2] : h(k + 2, k - 1);
    double beta, scale;
    if (!householder(x0, x1 * x1 + x2 * x2, beta, tau, scale)) return false;
    v1 = x1 * scale;
    v2 = x2 * scale;
    if (k == im && k > il) h(k, k - 1) = -h(k, k - 1);
    else if (k != im) h(k, k - 1) = beta;
    return true;
}

// Round-off below the Hessenberg band that a sweep from im on [., iu] leaves: zeroed.
template <class H>
void clean_below_band(H h, Eigen::Index im, Eigen::Index iu) {
    for (Eigen::Index i = im + 2; i <= iu; ++i) {
        h(i, i - 2) = 0.0;
        if (i > im + 2) h(i, i - 3) = 0.0;
    }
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
// at all): a select would keep the loops from vectorising. (The ctest's case of a skipped Hessenberg
// column beside a reflecting one differs without it.)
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
        double tail = 0.0, beta, tau, scale;
        for (Eigen::Index i = first + 1; i < n; ++i) tail += h_(i, k) * h_(i, k);
        if (!householder(alpha, tail, beta, tau, scale)) continue;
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
// reflector applied to the window only (the last, at iu - 1, on two rows and columns).
void EigenvalueSolver::francis_step(Eigen::Index il, Eigen::Index iu, Eigen::Index im, const double* bulge) {
    const auto h = [this](Eigen::Index i, Eigen::Index j) -> double& { return h_(i, j); };
    for (Eigen::Index k = im; k <= iu - 1; ++k) {
        double tau, v1, v2;
        if (!chase_reflector(h, k, il, iu, im, bulge, tau, v1, v2)) continue;
        if (k == iu - 1) {
            for (Eigen::Index j = iu - 1; j <= iu; ++j) {
                const double t = tau * (h_(iu - 1, j) + v1 * h_(iu, j));
                h_(iu - 1, j) -= t;
                h_(iu, j) -= t * v1;
            }
            for (Eigen::Index i = il; i <= iu; ++i) {
                const double t = tau * (h_(i, iu - 1) + v1 * h_(i, iu));
                h_(i, iu - 1) -= t;
                h_(i, iu) -= t * v1;
            }
            continue;
        }
        for (Eigen::Index j = k; j <= iu; ++j) {
            const double t = tau * (h_(k, j) + v1 * h_(k + 1, j) + v2 * h_(k + 2, j));
            h_(k, j) -= t;
            h_(k + 1, j) -= t * v1;
            h_(k + 2, j) -= t * v2;
        }
        for (Eigen::Index i = il; i <= std::min(iu, k + 3); ++i) {
            const double t = tau * (h_(i, k) + v1 * h_(i, k + 1) + v2 * h_(i, k + 2));
            h_(i, k) -= t;
            h_(i, k + 1) -= t * v1;
            h_(i, k + 2) -= t * v2;
        }
    }
    clean_below_band(h, im, iu);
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
            double tail = 0.0, beta, scale;
            for (Eigen::Index i = first + 1; i < n; ++i) tail += at(i, k, lane) * at(i, k, lane);
            v[first * L + lane] = 1.0;
            if (!householder(alpha, tail, beta, tau[lane], scale)) {  // tau stays 0
                for (Eigen::Index i = first + 1; i < n; ++i) v[i * L + lane] = 0.0;
                continue;
            }
            any = reflect[lane] = true;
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
            reflect[lane] = chase_reflector(lane_of(lane), k, il_[lane], iu_[lane], im_[lane], bulge_[lane].data(),
                                            tau[lane], v1[lane], v2[lane]);  // writes nothing where false
        }
        apply_reflector<L>(h_.data(), k + k * ld_, ld_, 1, j_high - k + 1, reflect, tau, v1, v2);
        apply_reflector<L>(h_.data(), i_low + k * ld_, 1, ld_, std::min(j_high, k + 3) - i_low + 1, reflect, tau, v1,
                           v2);
    }
    for (int lane = 0; lane < count_; ++lane)  // each lane's own range
        if (sweeping_[lane]) clean_below_band(lane_of(lane), im_[lane], iu_[lane]);
}

void EigenvalueSolver4::iterate() {
    for (int lane = 0; lane < count_; ++lane) {
        norm_[lane] = band_norm(lane_of(lane), n_);
        considered_zero_[lane] = considered_zero(norm_[lane]);
        iu_[lane] = n_ - 1;
        iter_[lane] = total_[lane] = 0;
        exshift_[lane] = 0.0;
    }
    for (bool any = true; any;) {
        any = false;
        for (int lane = 0; lane < count_; ++lane) {
            const auto h = lane_of(lane);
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
