#include "bogie/critical_speed.hpp"

#include <stdexcept>

#include "bogie/batch.hpp"
#include "bogie/case_batch.hpp"
#include "bogie/checks.hpp"

namespace bogie {
namespace {
void validate_speed_search(double lowest, double highest, int grid_points, double speed_tolerance) {
    validate_speed(lowest, "lowest speed");
    validate_speed(highest, "highest speed");
    if (!(highest > lowest))
        out_of_range("highest speed", highest * 3.6, describe_range({lowest * 3.6, kMaxSpeedKmh, false, true}), "km/h",
                     " (above the lowest speed)");
    check_in_range("grid_points", grid_points, at_least(2.0));
    check_positive("speed_tolerance", speed_tolerance, "m/s");
}

// index(speeds) -> the stability index at each speed. Grid first (one batch), then bisection of
// the first stable-to-unstable bracket, which keeps [stable, unstable] whatever the shape inside.
template <class Index>
CriticalSpeedResult find_critical_speed(Index index, double lowest, double highest, int grid_points,
                                        double speed_tolerance) {
    const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(grid_points, lowest, highest);
    const Eigen::VectorXd grid_zeta = index(grid);
    CriticalSpeedResult result{CriticalSpeedStatus::stable_throughout, highest, lowest, highest, grid_points};
    if (grid_zeta(0) >= 0.0) {
        result.status = CriticalSpeedStatus::unstable_at_lowest_speed;
        result.speed = lowest;
        result.upper_speed = lowest;
        return result;
    }
    Eigen::Index first_unstable = -1;
    for (Eigen::Index i = 1; i < grid_zeta.size() && first_unstable < 0; ++i)
        if (grid_zeta(i) >= 0.0) first_unstable = i;
    if (first_unstable < 0) return result;
    double lo = grid(first_unstable - 1), hi = grid(first_unstable);
    while (hi - lo > speed_tolerance) {
        const double mid = 0.5 * (lo + hi);
        (index(Eigen::VectorXd::Constant(1, mid))(0) < 0.0 ? lo : hi) = mid;
        ++result.evaluations;
    }
    result.status = CriticalSpeedStatus::found;
    result.lower_speed = lo;
    result.upper_speed = hi;
    result.speed = 0.5 * (lo + hi);
    return result;
}
}  // namespace

CriticalSpeedResult critical_speed(const BogieParameters& p, const Eigen::MatrixXd& gains, Configuration config,
                                   double lowest, double highest, int grid_points, double speed_tolerance,
                                   double neutral_tolerance, int threads) {
    validate_speed_search(lowest, highest, grid_points, speed_tolerance);
    if (gains.rows() > 1) throw std::invalid_argument("critical_speed takes one gain vector (gains of shape (1, 4))");
    return find_critical_speed(
        [&](const Eigen::VectorXd& speeds) {
            return zeta_max_batch({{p}, speeds, gains, config}, neutral_tolerance, speeds.size() > 1 ? threads : 1);
        },
        lowest, highest, grid_points, speed_tolerance);
}

CriticalSpeedResult critical_speed_delayed(const BogieParameters& p, const Eigen::MatrixXd& gains, double delay,
                                           const DelayOptions& options, double lowest, double highest,
                                           int grid_points, double speed_tolerance, int threads) {
    validate_speed_search(lowest, highest, grid_points, speed_tolerance);
    if (gains.rows() != 1) throw std::invalid_argument("critical_speed_delayed takes one gain vector (shape (1, 4))");
    const Eigen::VectorXd delays = Eigen::VectorXd::Constant(1, delay);
    DelayOptions search = options;
    search.check_nodes = 0;  // the search itself is not checked; its answer is, below
    auto index = [&](const Eigen::VectorXd& speeds, const DelayOptions& o) {
        const CaseBatch cases{{p}, speeds, gains, Configuration::with_oscillators};
        return Eigen::MatrixXd(delayed_index_batch(cases, delays, o, speeds.size() > 1 ? threads : 1));
    };
    CriticalSpeedResult result = find_critical_speed(
        [&](const Eigen::VectorXd& speeds) { return Eigen::VectorXd(index(speeds, search).col(0)); }, lowest, highest,
        grid_points, speed_tolerance);
    if (options.check_nodes > 0) result.node_spread = index(Eigen::VectorXd::Constant(1, result.speed), options)(0, 3);
    return result;
}

}  // namespace bogie
