// The direct sum on several ranks (docs/mpi.md §3): every rank's sources gathered in the order of a
// one-rank run (the SDK's AllMassive), each rank computing the rows of its own particles. Every row
// then sums its sources in the one-rank order, so the accelerations are bit-identical to a one-rank
// run's whenever that run's particles are in ID order within each type (always, for particles made
// by the initial conditions; a snapshot's IDs out of order leave differences of round-off).
#pragma once

#include <cloudfall/all_massive.hpp>

#include <cstdint>

#include "direct_sum.hpp"

namespace cloudfall::direct_gravity {

// local: this rank's sources (eps only in SmoothingLength mode); all: AllMassive gathered with
// eps as the length; active: this rank's particles to compute for (massive order; null: all).
// Writes gx, gy, gz, phi for those of this rank's particles.
void direct_sum_distributed(const DirectSumInput& local, const AllMassive& all, const std::uint8_t* active,
                            double* gx, double* gy, double* gz, double* phi);

}  // namespace cloudfall::direct_gravity
