// Past actuator forces for the delayed control: a ring buffer of the samples u(k h) and cubic
// Lagrange interpolation between them, so a delay that is not a multiple of the step keeps RK4's
// fourth order. Before t = 0 the history is constant (the initial state's force).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace bogie {

class DelayLine {
public:
    DelayLine(double step, double delay, const Eigen::Vector2d& initial)
        : step_(step), initial_(initial),
          samples_(static_cast<std::size_t>(std::ceil(delay / step)) + 8, initial) {}

    // Appends u(k h) for the next k = 0, 1, 2, ...
    void push(const Eigen::Vector2d& u) {
        ++latest_;
        samples_[static_cast<std::size_t>(latest_) % samples_.size()] = u;
    }

    // u(s): the constant history for s <= 0; else the cubic through the four samples around s,
    // never reaching back past k = 0 (the history joins the motion with a kink there, which a
    // straddling cubic would smear) nor beyond the newest sample (so it extrapolates when
    // delay < step, and has a lower degree while fewer than four samples exist).
    Eigen::Vector2d at(double s) const {
        if (s <= 0.0) return initial_;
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
    std::vector<Eigen::Vector2d> samples_;
    long long latest_ = -1;
};

}  // namespace bogie
