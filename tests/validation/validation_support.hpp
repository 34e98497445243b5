// Helpers for validations that run the cloudfall executable and read what it wrote.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "cloudfall/particles.hpp"

namespace validation {

// Runs `cloudfall run <source>/<config> --output <binary>/tests/runs/<name> <extra>` and returns the
// output folder; fails the test (REQUIRE) on a non-zero exit.
std::string run_config(const std::string& config, const std::string& name, const std::string& extra = "");

// stats.csv as columns by name.
std::map<std::string, std::vector<double>> read_stats(const std::string& dir);

// A snapshot's particles.
cloudfall::Particles read_particles(const std::string& path, double* time = nullptr);

// The radius enclosing each mass fraction f (about the centre of mass).
std::vector<double> lagrangian_radii(const cloudfall::Particles& p, const std::vector<double>& fractions);

// The radius of the densest shell about the origin: the mass-weighted density in radial bins of
// width w (the Sedov blast's shock).
double peak_radius(const cloudfall::Particles& p, double w = 0.01);

// <dir>/snapshot_NNNN.h5.
std::string snapshot_path(const std::string& dir, int k);

// The mass of every particle of every type.
double total_mass(const cloudfall::Particles& p);

// The largest |v[i] - v[0]| of a column.
double max_abs_change(const std::vector<double>& v);

}  // namespace validation
