// Batch entry points: many eigen-solves in one call, spread over threads. No Python in here; the
// bindings release the GIL around these calls.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "bogie/case_batch.hpp"
#include "bogie/delay.hpp"
#include "bogie/stability.hpp"

namespace bogie {

// threads <= 0: all hardware threads.
Eigen::VectorXd zeta_max_batch(const CaseBatch& cases, double neutral_tolerance = kDefaultNeutralTolerance,
                               int threads = 0);
// Eigenvalues of every case (rows: cases, columns: 2 * DOF count).
Eigen::MatrixXcd eigenvalues_batch(const CaseBatch& cases, int threads = 0);
// Eigenvalues and unit eigenvectors of every case.
std::vector<Modes> modes_batch(const CaseBatch& cases, int threads = 0);

// Validates a delayed batch (cases with gains, delays [s] broadcast against them, the options);
// returns its case count.
long long validate_delays(const CaseBatch& cases, const Eigen::VectorXd& delays, const DelayOptions& options);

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
}  // namespace bogie
