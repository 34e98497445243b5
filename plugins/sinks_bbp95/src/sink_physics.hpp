// The arithmetic of sink particles (Bate, Bonnell & Price 1995, "BBP95"; creation checks after
// Federrath et al. 2010), free of the module around it so that tests can call it directly.
// Code units throughout, G = 1.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace cloudfall::sinks {

using Vec3 = std::array<double, 3>;

// A point mass with its intrinsic angular momentum: what a sink carries, and what a group of gas
// particles merges into.
struct Body {
  double m = 0;
  Vec3 x{}, v{}, a{};
  Vec3 spin{};  // about its own centre of mass
};

// Adds body b to body a so that mass, momentum and angular momentum (orbital + spin) are conserved
// to round-off: m' = m_a + m_b, x' and v' the centres of mass and momentum, a' the mass-weighted
// acceleration, and spin' = spin_a + spin_b + the orbital angular momentum of the two about their
// common centre of mass, μ (x_b - x_a) × (v_b - v_a) with μ = m_a m_b / m'.
void absorb(Body& a, const Body& b);

// The gas particles of a candidate group (the candidate and every gas particle within the
// accretion radius of it), structure of arrays.
struct Group {
  std::vector<double> x, y, z, vx, vy, vz, ax, ay, az, m, h, u, phi;
  std::size_t size() const { return m.size(); }
};

// The energies of a group in its centre-of-mass frame (BBP95 §2.2): thermal Σ m u, kinetic
// ½ Σ m |v - v_cm|², rotational ½ Σ m |(x - x_cm) × (v - v_cm)|² / |x - x_cm|², and gravitational
// -½ Σ_{i≠j} m_i m_j ψ(r_ij, ε_ij), the cubic-spline softened pair potential of the gravity
// modules (softened_gravity.hpp) with ε_ij = (h_i + h_j) / 2.
struct GroupEnergies {
  double thermal = 0, kinetic = 0, rotational = 0, gravitational = 0;
  double alpha() const { return thermal / -gravitational; }     // thermal / |gravitational|
  double beta() const { return rotational / -gravitational; }   // rotational / |gravitational|
  double total() const { return thermal + kinetic + gravitational; }
};
GroupEnergies group_energies(const Group& g);

// The group's ∇·v test: Σ_j m_j (v_j - v_c) · (x_j - x_c) about the candidate c (= d/dt of half
// its moment of inertia about the candidate; negative for a converging flow).
double convergence(const Group& g, std::size_t candidate);

// Why a candidate did or did not become a sink.
enum class Verdict { Formed, TooFew, NotMinimum, Diverging, NotJeansUnstable, Rotating, Unbound };
const char* verdict_name(Verdict v);

// The creation checks on a group whose entry `candidate` exceeds the density threshold and lies
// outside every existing sink's reach (the module checks those two): at least `min_members`
// particles; the candidate at the potential minimum of the group; converging flow; α ≤ 1/2
// (Jeans unstable); α + β ≤ 1 (rotation does not hold it up); E_th + E_kin + E_grav < 0 (bound).
Verdict creation_verdict(const Group& g, std::size_t candidate, std::size_t min_members, GroupEnergies* e = nullptr);

// The whole group as one body (a new sink): its mass, centres of mass and momentum, and the spin
// Σ m (x - x_cm) × (v - v_cm), accumulated with absorb() in the group's order.
Body merge_group(const Group& g);

// The specific two-body energy and angular momentum of gas at (dx, dv) relative to a sink of mass
// M (BBP95's accretion test: bound, ½|dv|² - (M + m)/|dx| < 0, and |dx × dv| below that of a
// circular orbit at the accretion radius, (M + m) r_acc).
struct BoundTest {
  double energy = 0;  // specific
  bool accrete = false;
};
BoundTest accretion_test(const Vec3& dx, const Vec3& dv, double sink_mass, double gas_mass, double r_acc);

}  // namespace cloudfall::sinks
