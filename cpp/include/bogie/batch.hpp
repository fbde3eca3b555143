// Batch entry points: many eigen-solves in one call, spread over threads. No Python in here; the
// bindings release the GIL around these calls.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "bogie/model.hpp"
#include "bogie/stability.hpp"

namespace bogie {

// A batch of cases i = 0..n-1, each (params[i], speeds[i], gains.row(i)); any of the three may have
// a single entry that is used for every case (broadcast). gains has 4 columns, or 0 rows for the
// open loop (and must have 0 rows for the passive configuration).
struct CaseBatch {
    std::vector<BogieParameters> params;
    Eigen::VectorXd speeds;  // [m/s]
    Eigen::MatrixXd gains;   // n x 4, 1 x 4 or 0 x 4
    Configuration config = Configuration::with_oscillators;

    long long size() const;  // validates the shapes; throws std::invalid_argument naming the input
};

// The case count after broadcasting an input of n entries against `current` cases (1 broadcasts);
// throws std::invalid_argument naming the input otherwise.
long long broadcast_size(long long current, long long n, const char* name);
// The entry of an input of `count` entries that case i uses (a single entry serves every case).
inline long long broadcast_index(long long count, long long i) { return count == 1 ? 0 : i; }

// threads <= 0: all hardware threads.
Eigen::VectorXd zeta_max_batch(const CaseBatch& cases, double neutral_tolerance = kDefaultNeutralTolerance,
                               int threads = 0);
// Eigenvalues of every case (rows: cases, columns: 2 * DOF count).
Eigen::MatrixXcd eigenvalues_batch(const CaseBatch& cases, int threads = 0);
// Eigenvalues and unit eigenvectors of every case.
std::vector<Modes> modes_batch(const CaseBatch& cases, int threads = 0);

// The delayed closed loop u(t) = -K_c z(t - tau): x' = A x(t) - B G x(t - tau), G = K_c D T_1.
enum class CtaForm { reduced, full };
struct DelayOptions {
    int nodes = 20;                            // Chebyshev nodes N (the paper: 20 points)
    double band = 2.0 * kPi * 60.0;  // |Im lambda| limit of the index [rad/s]
    CtaForm form = CtaForm::reduced;
    double neutral_tolerance = kDefaultNeutralTolerance;
    // > 0: the index is also computed with this many nodes, and the difference of the two reported
    // (the CTA's convergence, checked wherever a delayed result is reported); 0: not checked.
    int check_nodes = 0;
};

// The system matrix whose eigenvalues approximate the delayed spectrum of case i (the undelayed
// closed loop when tau = 0). delays has 1 or n entries [s]; cases need gains.
Eigen::MatrixXd delayed_system_matrix(const CaseBatch& cases, const Eigen::VectorXd& delays, long long i,
                                      const DelayOptions& options);
// Rows: cases; columns: zeta_max in the band, spectral abscissa in the band, roots in the band, and
// |zeta_max(nodes) - zeta_max(check_nodes)| (NaN unless options.check_nodes > 0).
Eigen::MatrixXd delayed_index_batch(const CaseBatch& cases, const Eigen::VectorXd& delays,
                                    const DelayOptions& options, int threads = 0);
// Eigenvalues of every case's approximation with the state part (first 2 * DOF rows, the state at
// theta = 0) of each unit eigenvector.
std::vector<Modes> delayed_modes_batch(const CaseBatch& cases, const Eigen::VectorXd& delays,
                                       const DelayOptions& options, int threads = 0);
enum class CriticalSpeedStatus { found, stable_throughout, unstable_at_lowest_speed };

struct CriticalSpeedResult {
    CriticalSpeedStatus status;
    double speed;          // [m/s]; the lowest speed with zeta_max = 0 when found
    double lower_speed;    // the bracket of the root at convergence [m/s]
    double upper_speed;
    int evaluations;
    // Delayed search with check_nodes > 0: the index spread between the node counts at `speed`.
    double node_spread = std::numeric_limits<double>::quiet_NaN();
};

// Lowest speed in [lowest, highest] at which zeta_max (any mode) crosses 0 from below: zeta_max on a
// grid of grid_points speeds (one batch), then bisection of the first bracket to speed_tolerance.
CriticalSpeedResult critical_speed(const BogieParameters& p, const Eigen::MatrixXd& gains, Configuration config,
                                   double lowest, double highest, int grid_points, double speed_tolerance,
                                   double neutral_tolerance = kDefaultNeutralTolerance, int threads = 0);
// The same with the delayed control: the band-limited index of the CTA (options) at each speed.
CriticalSpeedResult critical_speed_delayed(const BogieParameters& p, const Eigen::MatrixXd& gains, double delay,
                                           const DelayOptions& options, double lowest, double highest,
                                           int grid_points, double speed_tolerance, int threads = 0);

}  // namespace bogie
