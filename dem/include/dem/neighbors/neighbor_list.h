#pragma once
// Verlet neighbour list of sphere pairs (and sphere-wall candidates) with a skin, built on a
// hierarchical grid so that beds with large size ratios (coke: 0.15-4.76 mm, ratio ~30) stay
// O(N): spheres are sorted into levels of doubling radius; each level has its own hashed cell
// grid with cell size 2 r_max(level) + skin. A sphere finds partners of its own level in the 27
// surrounding cells (keeping j > i) and partners of every larger level in the at most 3x3x3
// cells of that level that its search box touches (Ogarko & Luding 2012, Comput. Phys. Commun.
// 183:931). The list is rebuilt only when some sphere (or wall) moved more than half the skin
// since the last build. Per-contact history (history_size doubles per pair) is carried over by
// matching pairs across rebuilds.
#include <cstdint>
#include <vector>

#include "dem/core/types.h"
#include "dem/walls/wall.h"

namespace dem {

class ParticleSystem;

class NeighborList {
 public:
  NeighborList(real skin, std::size_t history_size);

  /// True if any sphere moved more than skin/2 or any wall more than skin/2 since the last build.
  bool needs_rebuild(const ParticleSystem& system, const std::vector<Wall>& walls) const;
  /// True if a wall moved (or a plate turned) more than skin/2 since the last build.
  bool walls_need_rebuild(const std::vector<Wall>& walls) const;
  /// Sphere positions at the last build (empty before the first).
  const std::vector<Vec3>& reference_positions() const { return reference_positions_; }
  /// Rebuilds the pair list and wall candidate lists, carrying history over.
  void build(const ParticleSystem& system, const std::vector<Wall>& walls);

  real skin() const { return skin_; }
  std::size_t history_size() const { return history_size_; }
  std::size_t n_pairs() const { return first_.size(); }
  std::size_t n_builds() const { return n_builds_; }

  // Pair p joins first()[p] and second()[p]; its history is history() + p * history_size().
  const std::vector<index_t>& first() const { return first_; }
  const std::vector<index_t>& second() const { return second_; }
  std::vector<real>& history() { return history_; }
  const std::vector<real>& history() const { return history_; }

  // Wall w's candidates: wall_spheres(w)[k], history wall_history(w) + k * history_size().
  const std::vector<index_t>& wall_spheres(std::size_t w) const { return wall_spheres_[w]; }
  std::vector<real>& wall_history(std::size_t w) { return wall_history_[w]; }
  const std::vector<real>& wall_history(std::size_t w) const { return wall_history_[w]; }
  std::size_t n_walls() const { return wall_spheres_.size(); }

  /// Everything needed to continue bit-identically after a restart.
  struct State {
    std::vector<index_t> first, second;
    std::vector<real> history;
    std::vector<std::vector<index_t>> wall_spheres;
    std::vector<std::vector<real>> wall_history;
    std::vector<Vec3> reference_positions, reference_wall_displacements;
    std::vector<real> reference_wall_angles;
  };
  State state() const;
  void set_state(State s);

  /// Memory held by the list [bytes].
  std::size_t memory_bytes() const;

 private:
  real skin_;
  std::size_t history_size_;
  std::size_t n_builds_ = 0;
  std::vector<index_t> first_, second_;
  std::vector<real> history_;
  std::vector<index_t> offsets_;  // CSR offsets of first_ (pairs are sorted by first)
  std::vector<std::vector<index_t>> wall_spheres_;
  std::vector<std::vector<real>> wall_history_;
  std::vector<Vec3> reference_positions_;
  std::vector<Vec3> reference_wall_displacements_;
  std::vector<real> reference_wall_angles_;
  std::vector<real> reference_wall_reach_;  // max distance of a wall point from its rotation centre
};

}  // namespace dem
