#include "bogie/batch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bogie/checks.hpp"
#include "bogie/delay.hpp"
#include "bogie/eigenvalues.hpp"
#include "bogie/model.hpp"
#include "bogie/parallel.hpp"

namespace bogie {
namespace {

// The system matrix of one case, reusing the state space while parameters and speed repeat.
class CaseMatrices {
public:
    explicit CaseMatrices(const CaseBatch& cases) : cases_(cases) {}

    const Eigen::MatrixXd& system_matrix(long long i) {
        const long long pi = broadcast_index(static_cast<long long>(cases_.params.size()), i);
        const long long si = broadcast_index(cases_.speeds.size(), i);
        if (pi != param_index_ || si != speed_index_) {
            ss_ = state_space(cases_.params[pi], cases_.speeds(si), cases_.config);
            if (cases_.gains.rows() > 0) full_output_ = output_matrix_full_state(cases_.params[pi]);
            param_index_ = pi;
            speed_index_ = si;
            gain_index_ = -1;
        }
        if (cases_.gains.rows() == 0) return ss_.A;
        const long long gi = broadcast_index(cases_.gains.rows(), i);
        if (gi != gain_index_) {
            const Eigen::Vector4d k = cases_.gains.row(gi).transpose();
            closed_.noalias() = ss_.A - ss_.B * gain_matrix(k) * full_output_;
            gain_index_ = gi;
        }
        return closed_;
    }

    // A, B and G = K_c D T_1 of case i (G empty without gains).
    const StateSpace& open_loop(long long i) {
        system_matrix(i);
        return ss_;
    }
    Eigen::MatrixXd feedback(long long i) {
        system_matrix(i);
        const long long gi = cases_.gains.rows() == 1 ? 0 : i;
        const Eigen::Vector4d k = cases_.gains.row(gi).transpose();
        return gain_matrix(k) * full_output_;
    }

private:
    const CaseBatch& cases_;
    StateSpace ss_;
    Eigen::MatrixXd full_output_, closed_;
    long long param_index_ = -1, speed_index_ = -1, gain_index_ = -1;
};

}  // namespace

// The eigenvalues of cases [begin, end), four at a time (EigenvalueSolver4; the last one to three
// alone: four lanes cost the same whatever their number), each handed to use(i, values); a case whose
// QR fails in a lane is solved alone, which throws with the case's description.
template <class Use>
void eigenvalues_by_four(const CaseBatch& cases, long long begin, long long end, Use use) {
    constexpr int kLanes = EigenvalueSolver4::kLanes;
    CaseMatrices matrices(cases);
    EigenvalueSolver one;
    EigenvalueSolver4 four;
    std::array<Eigen::MatrixXd, kLanes> built;
    const Eigen::MatrixXd* lanes[kLanes];
    const long long grouped = begin + (end - begin) / kLanes * kLanes;
    for (long long first = begin; first < grouped; first += kLanes) {
        for (int l = 0; l < kLanes; ++l) {
            built[l] = for_case(cases, first + l, [&]() -> const Eigen::MatrixXd& { return matrices.system_matrix(first + l); });
            lanes[l] = &built[l];
        }
        four.compute(lanes, kLanes);
        for (int l = 0; l < kLanes; ++l) {
            const long long i = first + l;
            if (four.failed(l)) use(i, for_case(cases, i, [&]() -> const Eigen::VectorXcd& { return one.compute(built[l]); }));
            else use(i, four.values(l));
        }
    }
    for (long long i = grouped; i < end; ++i)  // in order, so that the matrices' cache keeps its state space
        use(i, for_case(cases, i, [&]() -> const Eigen::VectorXcd& { return one.compute(matrices.system_matrix(i)); }));
}

Eigen::VectorXd zeta_max_batch(const CaseBatch& cases, double neutral_tolerance, int threads) {
    validate_neutral_tolerance(neutral_tolerance);
    const long long n = cases.size();
    Eigen::VectorXd result(n);
    parallel_for(n, threads, [&](long long begin, long long end) {
        eigenvalues_by_four(cases, begin, end, [&](long long i, const Eigen::VectorXcd& values) {
            result(i) = for_case(cases, i, [&] { return zeta_max(values, neutral_tolerance); });
        });
    });
    return result;
}

Eigen::MatrixXcd eigenvalues_batch(const CaseBatch& cases, int threads) {
    const long long n = cases.size();
    Eigen::MatrixXcd result(n, 2 * dof_count(cases.config));
    parallel_for(n, threads, [&](long long begin, long long end) {
        eigenvalues_by_four(cases, begin, end,
                            [&](long long i, const Eigen::VectorXcd& values) { result.row(i) = values.transpose(); });
    });
    return result;
}

std::vector<Modes> modes_batch(const CaseBatch& cases, int threads) {
    const long long n = cases.size();
    std::vector<Modes> result(n);
    parallel_for(n, threads, [&](long long begin, long long end) {
        CaseMatrices matrices(cases);
        for (long long i = begin; i < end; ++i) result[i] = for_case(cases, i, [&] { return modes(matrices.system_matrix(i)); });
    });
    return result;
}

long long validate_delays(const CaseBatch& cases, const Eigen::VectorXd& delays, const DelayOptions& options) {
    const long long n = broadcast_size(cases.size(), delays.size(), "delays");
    if (cases.gains.rows() == 0) throw std::invalid_argument("a delay acts in the feedback: give gains");
    for (Eigen::Index i = 0; i < delays.size(); ++i) validate_delay(delays(i));
    validate_nodes(options.nodes);
    validate_band(options.band);
    validate_neutral_tolerance(options.neutral_tolerance);
    return n;
}

namespace {
Eigen::MatrixXd delayed_matrix(CaseMatrices& matrices, long long i, double tau, const DelayOptions& options) {
    if (tau < kMinResolvedDelay) return matrices.system_matrix(i);  // no delay, the same band-limited index
    const StateSpace& ss = matrices.open_loop(i);
    return cta_matrix(ss.A, -ss.B, matrices.feedback(i), tau, options);
}

}  // namespace

Eigen::MatrixXd delayed_system_matrix(const CaseBatch& cases, const Eigen::VectorXd& delays, long long i,
                                      const DelayOptions& options) {
    const long long n = validate_delays(cases, delays, options);
    check_in_range("case index", static_cast<double>(i), {0.0, static_cast<double>(n), true, false});
    CaseMatrices matrices(cases);
    return delayed_matrix(matrices, i, delays(broadcast_index(delays.size(), i)), options);
}

std::vector<Modes> delayed_modes_batch(const CaseBatch& cases, const Eigen::VectorXd& delays,
                                       const DelayOptions& options, int threads) {
    const long long n = validate_delays(cases, delays, options);
    const Eigen::Index states = 2 * dof_count(cases.config);
    std::vector<Modes> result(n);
    parallel_for(n, threads, [&](long long begin, long long end) {
        CaseMatrices matrices(cases);
        for (long long i = begin; i < end; ++i) {
            const double tau = delays(broadcast_index(delays.size(), i));
            Modes all = for_case(cases, i, [&] { return modes(delayed_matrix(matrices, i, tau, options)); });
            Eigen::MatrixXcd top = all.vectors.topRows(states);
            for (Eigen::Index j = 0; j < top.cols(); ++j) {
                const double norm = top.col(j).norm();
                if (norm > 0.0) top.col(j) /= norm;
            }
            result[i] = Modes{std::move(all.values), std::move(top)};
        }
    });
    return result;
}

Eigen::MatrixXd delayed_index_batch(const CaseBatch& cases, const Eigen::VectorXd& delays,
                                    const DelayOptions& options, int threads) {
    const long long n = validate_delays(cases, delays, options);
    if (options.check_nodes != 0) validate_nodes(options.check_nodes);
    DelayOptions check = options;
    check.nodes = options.check_nodes;
    Eigen::MatrixXd result(n, 4);
    parallel_for(n, threads, [&](long long begin, long long end) {
        CaseMatrices matrices(cases);
        EigenvalueSolver solver;
        auto index_of = [&](long long i, double tau, const DelayOptions& o) {
            return for_case(cases, i, [&] {
                return band_limited_index(solver.compute(delayed_matrix(matrices, i, tau, o)), o.band, o.neutral_tolerance);
            });
        };
        for (long long i = begin; i < end; ++i) {
            const double tau = delays(broadcast_index(delays.size(), i));
            const DelayIndex index = index_of(i, tau, options);
            const double spread = options.check_nodes > 0 ? std::abs(index.zeta_max - index_of(i, tau, check).zeta_max)
                                                          : std::numeric_limits<double>::quiet_NaN();
            result.row(i) << index.zeta_max, index.spectral_abscissa, index.roots_in_band, spread;
        }
    });
    return result;
}

}  // namespace bogie
