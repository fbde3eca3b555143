// The critical speed: the lowest speed at which the stability index crosses 0, found on a grid of
// speeds (one batch) and refined by bisection; without delay (zeta_max) and with it (the CTA's
// band-limited index).
#pragma once

#include <limits>

#include <Eigen/Dense>

#include "bogie/delay.hpp"
#include "bogie/model.hpp"
#include "bogie/parameters.hpp"
#include "bogie/stability.hpp"

namespace bogie {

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
