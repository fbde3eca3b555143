// Past actuator forces for the delayed control: a ring buffer of the samples u(k h) and cubic
// Lagrange interpolation between them, so a delay that is not a multiple of the step keeps RK4's
// fourth order. Before t = 0 the history is constant (the initial state's force), or a given
// function on [-tau, 0] (a Chebyshev interpolant: the shooting of delayed cycles needs the history
// among its unknowns).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "bogie/checks.hpp"
#include "bogie/parameters.hpp"

namespace bogie {

// theta_j = -tau (1 - cos(j pi / N)) / 2, j = 0..N: the Chebyshev points of the second kind on
// [-tau, 0], from theta_0 = 0 to theta_N = -tau (those of the CTA, in the same order).
inline Eigen::VectorXd history_nodes(double delay, int count) {
    check_in_range("history node count", count, at_least(2.0));
    check_positive("delay", delay, "s", " for a history");
    Eigen::VectorXd theta(count);
    const int n = count - 1;
    for (int j = 0; j < count; ++j) theta(j) = -delay * (1.0 - std::cos(j * kPi / n)) / 2.0;
    return theta;
}

// u(theta) on [-tau, 0] from its values at history_nodes (rows; 2 columns), by the barycentric
// formula (stable at any N; weights (-1)^j, halved at the ends).
class ChebyshevHistory {
public:
    ChebyshevHistory(double delay, Eigen::MatrixXd values)
        : nodes_(history_nodes(delay, static_cast<int>(values.rows()))), values_(std::move(values)) {}

    Eigen::Vector2d at(double theta) const {
        const Eigen::Index count = nodes_.size();
        double denominator = 0.0;
        Eigen::Vector2d numerator = Eigen::Vector2d::Zero();
        for (Eigen::Index j = 0; j < count; ++j) {
            const double difference = theta - nodes_(j);
            if (difference == 0.0) return values_.row(j).transpose();
            double weight = (j % 2 == 0) ? 1.0 : -1.0;
            if (j == 0 || j == count - 1) weight /= 2.0;
            weight /= difference;
            numerator += weight * values_.row(j).transpose();
            denominator += weight;
        }
        return numerator / denominator;
    }

private:
    Eigen::VectorXd nodes_;
    Eigen::MatrixXd values_;
};

class DelayLine {
public:
    DelayLine(double step, double delay, const Eigen::Vector2d& initial,
              std::optional<ChebyshevHistory> prehistory = std::nullopt)
        : step_(step), initial_(initial), prehistory_(std::move(prehistory)),
          samples_(static_cast<std::size_t>(std::ceil(delay / step)) + 8, initial) {}

    // Appends u(k h) for the next k = 0, 1, 2, ...
    void push(const Eigen::Vector2d& u) {
        ++latest_;
        samples_[static_cast<std::size_t>(latest_) % samples_.size()] = u;
    }

    // u(s): the history for s <= 0 (constant, or the prehistory); else the cubic through the four samples around s,
    // never reaching back past k = 0 (the history joins the motion with a kink there, which a
    // straddling cubic would smear) nor beyond the newest sample (so it extrapolates when
    // delay < step, and has a lower degree while fewer than four samples exist).
    Eigen::Vector2d at(double s) const {
        if (s <= 0.0) return prehistory_ ? prehistory_->at(s) : initial_;
        const double position = s / step_;
        const long long count = std::min<long long>(4, latest_ + 1);
        long long first = static_cast<long long>(std::floor(position)) - 1;
        first = std::max<long long>(0, std::min(first, latest_ - count + 1));
        Eigen::Vector2d value = Eigen::Vector2d::Zero();
        for (long long j = 0; j < count; ++j) {
            double weight = 1.0;
            for (long long m = 0; m < count; ++m)
                if (m != j) weight *= (position - static_cast<double>(first + m)) / static_cast<double>(j - m);
            value += weight * sample(first + j);
        }
        return value;
    }

private:
    const Eigen::Vector2d& sample(long long k) const { return samples_[static_cast<std::size_t>(k) % samples_.size()]; }

    double step_;
    Eigen::Vector2d initial_;
    std::optional<ChebyshevHistory> prehistory_;
    std::vector<Eigen::Vector2d> samples_;
    long long latest_ = -1;
};

}  // namespace bogie
