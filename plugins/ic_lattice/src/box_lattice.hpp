// Cubic and body-centred-cubic lattices filling a box (docs/physics/initial_conditions.md §6, `lattice`).
#pragma once

#include <cloudfall/params.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace cloudfall::lattice_ic {

enum class LatticeType { Cubic, Bcc };

// n[d] cells of edge spacing[d] = (hi − lo)[d] / n[d] along each axis. Cubic: one point per cell, at its
// centre, lo + (i + ½) a. Bcc: two, at lo + (i + ¼) a and lo + (i + ¾) a on all three axes at once (a
// corner and the body centre of the cell shifted by a/4), so that the lattice is symmetric in the box
// and the periodic images continue it across each face without a seam.
struct BoxLattice {
  LatticeType type = LatticeType::Cubic;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Ones();
  std::array<long long, 3> cells{1, 1, 1};

  int points_per_cell() const { return type == LatticeType::Bcc ? 2 : 1; }
  std::size_t count() const;
  Vec3 spacing() const;
  double volume() const;
  std::vector<Vec3> points() const;
};

// Cells per axis for a requested spacing: the nearest whole number (at least 1) of cells along each axis.
BoxLattice lattice_with_spacing(LatticeType type, const Vec3& lo, const Vec3& hi, double spacing);
// Cells per axis for about `target` points: spacing (points_per_cell × volume / target)^(1/3), then as above.
BoxLattice lattice_with_count(LatticeType type, const Vec3& lo, const Vec3& hi, std::size_t target);

}  // namespace cloudfall::lattice_ic
