#include "bogie/nonlinear.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bogie/checks.hpp"
#include "bogie/delay.hpp"
#include "bogie/delay_line.hpp"
#include "bogie/parallel.hpp"

namespace bogie {

double Disturbance::value(double t) const {
    const double local = t - start;
    if (kind == DisturbanceKind::none || local < 0.0 || local >= duration) return 0.0;
    switch (kind) {
        case DisturbanceKind::impulse: return amplitude;
        case DisturbanceKind::sine: return amplitude * std::sin(2.0 * kPi * frequency * local);
        case DisturbanceKind::sampled: {
            // Compared as doubles before the conversion, so a huge position is never cast.
            const double position = local / sample_interval, last = static_cast<double>(samples.size() - 1);
            if (position >= last) return position == last ? samples(samples.size() - 1) : 0.0;
            const auto k = static_cast<Eigen::Index>(position);
            const double f = position - static_cast<double>(k);
            return (1.0 - f) * samples(k) + f * samples(k + 1);
        }
        default: return 0.0;
    }
}

void validate(const Disturbance& d) {
    check_finite("disturbance amplitude", d.amplitude, "m");
    check_in_range("disturbance start", d.start, at_least(0.0), "s");
    check_in_range("disturbance duration", d.duration, {0.0, kInf, false, true}, "s");  // inf: for ever
    if (d.kind == DisturbanceKind::sine) check_positive("disturbance frequency", d.frequency, "Hz");
    if (d.kind == DisturbanceKind::sampled) {
        check_positive("disturbance sample_interval", d.sample_interval, "s");
        check_in_range("disturbance sample count", static_cast<double>(d.samples.size()), at_least(2.0));
        check_finite_entries("disturbance samples", d.samples, "m");
    }
}

void validate(const SimulationOptions& o) {
    check_positive("step", o.step, "s");
    check_positive("duration", o.duration, "s");
    if (o.step > o.duration)  // the end is the duration itself, named so (the Python layer matches on it)
        out_of_range("step", o.step, "(0, duration]", "s",
                     ": duration = " + format_number(o.duration) + " s, the run would take no step");
    check_in_range("duration / step", o.duration / o.step, {0.0, kMaxSteps, false, true}, "", ": too many steps");
    check_in_range("decimation", o.decimation, at_least(0.0), "", " (0 keeps no samples)");
    check_finite("speed_rate", o.speed_rate, "m/s^2");
    check_in_range("flange_margin", o.flange_margin, {0.0, kInf, true, true}, "m");  // inf: never stop
    check_in_range("divergence_limit", o.divergence_limit, {0.0, kInf, false, true});  // m, rad, m/s, rad/s
    check_positive("window", o.window, "s");
}

NonlinearModel::NonlinearModel(const BogieParameters& p, Configuration config, ContactGeometry geometry,
                               const Eigen::VectorXd& gains, double delay)
    : params_(p), geometry_(std::move(geometry)) {
    validate(p);
    validate_delay(delay);
    if (gains.size() == 0 && delay != 0.0) out_of_range("delay", delay, "{0}", "s", " without gains (open loop)");
    if (gains.size() != 0) validate_gains(gains);
    if (gains.size() != 0 && config == Configuration::passive)
        throw std::invalid_argument("gains need configuration = with_oscillators: the passive bogie has no oscillators");
    // The suspension alone: assemble at any speed and drop the wheel-rail part, which is recomputed
    // nonlinearly at every evaluation.
    SecondOrderModel m = assemble(p, 1.0, config);
    m.wheel_rail_stiffness.setZero();
    m.wheel_rail_damping.setZero();
    const StateSpace ss = state_space(m);
    const int n = dof_count(config);
    inverse_mass_ = m.mass.diagonal().cwiseInverse();
    input_ = ss.B.bottomRows(n);
    disturbance_ = ss.F.tail(n);  // M^-1 w: d(t) acts through the primary lateral springs (Eq. 1)
    feedback_ = Eigen::MatrixXd::Zero(2, 2 * n);
    if (gains.size() != 0) feedback_ = gain_matrix(gains) * output_matrix_full_state(p);
    delay_ = delay;
    dynamics_ = ss.A.bottomRows(n);
    if (gains.size() != 0 && !delayed_control()) dynamics_ -= input_ * feedback_;
}

Eigen::Vector2d NonlinearModel::control_force(const State& x) const { return -(feedback_ * x); }

Eigen::Vector2d NonlinearModel::wheel_rail_forces(int wheelset, const State& x, double speed) const {
    const int n = state_count() / 2;
    const int iy = 2 * wheelset, ipsi = iy + 1;
    const double y = x(iy), psi = x(ipsi), dy = x(n + iy), dpsi = x(n + ipsi);
    const BogieParameters& p = params_;
    const double l0 = p.contact_semispacing;
    // Creepages, the same magnitudes on both wheels (left +, right - in the longitudinal one).
    const double longitudinal = l0 * dpsi / speed + geometry_.half_radius_difference(y) / p.wheel_radius;
    const double lateral = dy / speed - psi;
    const double limit = p.friction_coefficient * p.axle_load / 2.0;
    // Per wheel, F_x = -f11 s xi_x and F_y = -f22 xi_y (s = +1 left, -1 right): with equal wheel
    // loads both resultants have the same magnitude, so one saturation factor serves both wheels,
    // whose lateral forces add and whose longitudinal forces make the yaw moment l0 (F_xL - F_xR).
    const double fx = -p.kalker_longitudinal * longitudinal, fy = -p.kalker_lateral * lateral;
    const double eps = saturation_factor(std::sqrt(fx * fx + fy * fy), limit);
    double force_y = 2.0 * eps * fy;
    double moment = 2.0 * l0 * eps * fx;
    force_y += flange_force(y, p.flange_clearance, p.flange_stiffness) - p.gravitational_lateral_stiffness * y;
    moment -= p.gravitational_yaw_stiffness * psi;
    return {force_y, moment};
}

void NonlinearModel::derivative(const State& x, double speed, const Eigen::Vector2d& u_delayed, double d,
                                State& dx) const {
    const int n = state_count() / 2;
    // A_s = [[0, I], [lower rows]]: the kinematic half is a copy, only the dynamic half multiplies.
    dx.head(n) = x.tail(n);
    dx.tail(n).noalias() = dynamics_ * x;
    for (int k = 0; k < 2; ++k) {
        const Eigen::Vector2d q = wheel_rail_forces(k, x, speed);
        dx(n + 2 * k) += inverse_mass_(2 * k) * q(0);
        dx(n + 2 * k + 1) += inverse_mass_(2 * k + 1) * q(1);
    }
    if (d != 0.0) dx.tail(n) += d * disturbance_;
    if (delayed_control()) dx.tail(n).noalias() += input_ * u_delayed;
}

namespace {

// max |y_w1| over the last two windows [T - 2w, T - w) and [T - w, T].
struct AmplitudeWindows {
    double last_start, previous_start;
    double last = 0.0, previous = 0.0;
    void record(double t, double y) {
        const double a = std::abs(y);
        if (t >= last_start) last = std::max(last, a);
        else if (t >= previous_start) previous = std::max(previous, a);
    }
};

// The fraction of a step of length dt at which wheelset DOF `index` meets |y| = clearance, from
// its value and rate at both ends; 1 if it does not (or only touches it at the start).
double contact_crossing(const State& a, const State& b, int index, int n_dof, double clearance, double dt) {
    const double y0 = a(index), y1 = b(index);
    const double g0 = std::abs(y0) - clearance, g1 = std::abs(y1) - clearance;
    if (g0 * g1 >= 0.0 || std::abs(g0) <= 1e-14) return 1.0;
    const double level = std::abs(y0) > clearance ? std::copysign(clearance, y0) : std::copysign(clearance, y1);
    const double v0 = dt * a(n_dof + index), v1 = dt * b(n_dof + index);
    auto hermite = [&](double s) {
        const double s2 = s * s, s3 = s2 * s;
        return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * v0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * v1 - level;
    };
    double low = 0.0, high = 1.0;
    const bool rising = hermite(0.0) < 0.0;
    for (int i = 0; i < 60; ++i) {
        const double middle = 0.5 * (low + high);
        ((hermite(middle) < 0.0) == rising ? low : high) = middle;
    }
    return 0.5 * (low + high);
}

void check_speed_range(double speed, const SimulationOptions& o) {
    validate_speed(speed);
    const double final_speed = speed + o.speed_rate * o.duration;
    if (closed(kMinSpeed, kMaxSpeed).contains(final_speed)) return;  // the refusal's text only when needed
    std::ostringstream why;
    why << ": speed_rate = " << o.speed_rate << " m/s^2 brings the speed there from " << speed * 3.6
        << " km/h by the end of the run";
    validate_speed(final_speed, "final speed", why.str());
}

}  // namespace

SimulationResult simulate(const NonlinearModel& model, double speed, const Eigen::VectorXd& x0,
                          const Disturbance& disturbance, const SimulationOptions& options,
                          const Eigen::MatrixXd& initial_history) {
    validate(options);
    validate(disturbance);
    check_speed_range(speed, options);
    const int ns = model.state_count();
    if (x0.size() != ns) {
        std::ostringstream msg;
        msg << "initial state has " << x0.size() << " entries, the model has " << ns << " states";
        throw std::invalid_argument(msg.str());
    }
    check_finite_entries("initial state", x0);

    const double h = options.step;
    const long long steps = static_cast<long long>(std::llround(options.duration / h));
    const double duration = static_cast<double>(steps) * h;
    const int keep = options.decimation;
    const long long kept = keep > 0 ? steps / keep + 1 : 0;
    const BogieParameters& p = model.parameters();
    const double flange_limit = p.flange_clearance + options.flange_margin;

    SimulationResult result;
    result.times.resize(kept);
    result.states.resize(kept, ns);
    AmplitudeWindows windows{duration - options.window, duration - 2.0 * options.window};

    State x = x0, k1(ns), k2(ns), k3(ns), k4(ns), stage(ns);
    std::optional<ChebyshevHistory> prehistory;
    if (initial_history.size() > 0) {
        check_positive("delay", model.delay(), "s", " for an initial history");
        if (initial_history.cols() != 2 || initial_history.rows() < 2)
            throw std::invalid_argument("initial history must have 2 columns (u1, u2) and at least 2 rows (nodes)");
        check_finite_entries("initial history", initial_history, "N");
        prehistory.emplace(model.delay(), initial_history);
    }
    DelayLine history(h, std::min(model.delay(), duration), model.control_force(x), prehistory);
    const Eigen::Vector2d none = Eigen::Vector2d::Zero();
    long long row = 0;
    const double tau = model.delay();
    const bool delayed = model.delayed_control();
    auto speed_at = [&](double t) { return speed + options.speed_rate * t; };
    // One RK4 step of length dt from time t; the delayed force is read at the stage times - tau.
    auto advance = [&](double t, double dt) {
        const Eigen::Vector2d u0 = delayed ? history.at(t - tau) : none;
        const Eigen::Vector2d u_half = delayed ? history.at(t + dt / 2 - tau) : none;
        const Eigen::Vector2d u1 = delayed ? history.at(t + dt - tau) : none;
        model.derivative(x, speed_at(t), u0, disturbance.value(t), k1);
        stage = x + (dt / 2) * k1;
        model.derivative(stage, speed_at(t + dt / 2), u_half, disturbance.value(t + dt / 2), k2);
        stage = x + (dt / 2) * k2;
        model.derivative(stage, speed_at(t + dt / 2), u_half, disturbance.value(t + dt / 2), k3);
        stage = x + dt * k3;
        model.derivative(stage, speed_at(t + dt), u1, disturbance.value(t + dt), k4);
        x += (dt / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
    };
    // The flange force has a kink at |y_w| = clearance: a step across it would drop RK4's order, so
    // the step is split where the motion meets the kink (located on the cubic Hermite interpolant
    // of y_w and dy_w/dt at the step's ends, accurate to O(h^4)).
    const int n_dof = ns / 2;
    const double clearance = p.flange_clearance;
    auto advance_across_contact = [&](double t, double dt) {
        double remaining = dt;
        for (int event = 0; event < 4 && p.flange_stiffness > 0.0; ++event) {
            const State start = x;
            advance(t, remaining);
            const double fraction = std::min(contact_crossing(start, x, 0, n_dof, clearance, remaining),
                                             contact_crossing(start, x, 2, n_dof, clearance, remaining));
            if (!(fraction < 1.0)) return;
            x = start;
            advance(t, fraction * remaining);
            t += fraction * remaining;
            remaining -= fraction * remaining;
        }
        advance(t, remaining);
    };
    auto finish = [&](SimulationStatus status, double t) {
        result.status = status;
        result.end_time = t;
        result.final_state = x;
        if (keep > 0 && (row == 0 || result.times(row - 1) < t)) {
            result.times.conservativeResize(row + 1);
            result.states.conservativeResize(row + 1, ns);
            result.times(row) = t;
            result.states.row(row) = x.transpose();
            ++row;
        }
        result.times.conservativeResize(row);
        result.states.conservativeResize(row, ns);
        result.amplitude = windows.last;
        result.previous_amplitude = windows.previous;
        if (prehistory) {  // the force of the end state joins the samples, then the nodes before t
            history.push(model.control_force(x));
            const Eigen::VectorXd theta = history_nodes(model.delay(), static_cast<int>(initial_history.rows()));
            result.final_history.resize(theta.size(), 2);
            for (Eigen::Index j = 0; j < theta.size(); ++j) result.final_history.row(j) = history.at(t + theta(j)).transpose();
        }
        return result;
    };

    for (long long step = 0;; ++step) {
        const double t = static_cast<double>(step) * h;
        // Outcome checks on every step, so an event is dated to within h and nothing non-finite
        // is ever integrated further.
        const double largest = x.cwiseAbs().maxCoeff();
        if (!(largest <= options.divergence_limit)) return finish(SimulationStatus::diverged, t);
        if (std::abs(x(0)) > flange_limit || std::abs(x(2)) > flange_limit)
            return finish(SimulationStatus::flange_exceeded, t);
        windows.record(t, x(0));
        if (keep > 0 && step % keep == 0) {
            result.times(row) = t;
            result.states.row(row) = x.transpose();
            ++row;
        }
        if (step == steps) break;
        if (delayed) history.push(model.control_force(x));
        // The delayed force has a kink at t = tau, where the history hands over to the motion; a
        // step across it would drop RK4 to second order, so it is split there.
        if (delayed && tau - t > 1e-9 * h && t + h - tau > 1e-9 * h) {
            advance_across_contact(t, tau - t);
            advance_across_contact(tau, t + h - tau);
        } else {
            advance_across_contact(t, h);
        }
    }
    return finish(SimulationStatus::completed, duration);
}

std::vector<SimulationResult> simulate_batch(const CaseBatch& cases, const Eigen::VectorXd& delays,
                                             const Eigen::MatrixXd& initial_states,
                                             const std::optional<ContactGeometry>& geometry,
                                             const Disturbance& disturbance, const SimulationOptions& options,
                                             int threads, const Eigen::MatrixXd& initial_histories) {
    long long n = cases.size();
    n = broadcast_size(n, delays.size(), "delays");
    n = broadcast_size(n, initial_states.rows(), "initial_states");
    const bool given_history = initial_histories.rows() > 0;
    if (given_history) {
        n = broadcast_size(n, initial_histories.rows(), "initial_histories");
        if (initial_histories.cols() < 4 || initial_histories.cols() % 2 != 0)
            throw std::invalid_argument("initial_histories must have 2 (N + 1) columns with N >= 1, got " +
                                        std::to_string(initial_histories.cols()));
    }
    validate(options);
    validate(disturbance);
    for (Eigen::Index i = 0; i < delays.size(); ++i) validate_delay(delays(i));

    std::vector<SimulationResult> results(static_cast<std::size_t>(n));
    parallel_for(n, threads, [&](long long begin, long long end) {
        for (long long i = begin; i < end; ++i) {
            const BogieParameters& p = cases.params[broadcast_index(static_cast<long long>(cases.params.size()), i)];
            Eigen::VectorXd gains;
            if (cases.gains.rows() > 0) gains = cases.gains.row(broadcast_index(cases.gains.rows(), i)).transpose();
            const NonlinearModel model(p, cases.config, geometry ? *geometry : ContactGeometry::from_parameters(p),
                                       gains, delays(broadcast_index(delays.size(), i)));
            Eigen::MatrixXd history;
            if (given_history) {  // the row [u1, u2 at theta_0, u1, u2 at theta_1, ...] as nodes x 2
                const Eigen::VectorXd row = initial_histories.row(broadcast_index(initial_histories.rows(), i));
                history = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(
                    row.data(), row.size() / 2, 2);
            }
            results[static_cast<std::size_t>(i)] =
                simulate(model, cases.speeds(broadcast_index(cases.speeds.size(), i)),
                         initial_states.row(broadcast_index(initial_states.rows(), i)).transpose(), disturbance, options,
                         history);
        }
    });
    return results;
}

}  // namespace bogie
