#include "dem/neighbors/neighbor_list.h"

#include <algorithm>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem/core/error.h"
#include "dem/particles/particle_system.h"

namespace dem {

namespace {

// Hashed cells of one grid level: spheres sorted by cell key, open-addressing table from key to
// the [begin, end) range of that cell in `sorted`.
struct GridLevel {
  real cell_size = 0;
  real max_radius = 0;
  std::vector<index_t> members;
  std::vector<std::uint64_t> keys;   // per sorted sphere
  std::vector<index_t> sorted;       // sphere indices sorted by key
  std::vector<std::uint64_t> table_key;
  std::vector<index_t> table_begin, table_end;
  std::uint64_t mask = 0;

  static constexpr std::uint64_t empty = ~std::uint64_t(0);
  static constexpr std::int64_t bias = std::int64_t(1) << 20;

  static std::uint64_t pack(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
    return (std::uint64_t(ix + bias) << 42) | (std::uint64_t(iy + bias) << 21) |
           std::uint64_t(iz + bias);
  }
  static std::uint64_t hash(std::uint64_t k) {  // splitmix64 finaliser
    k ^= k >> 30;
    k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 27;
    k *= 0x94d049bb133111ebULL;
    k ^= k >> 31;
    return k;
  }
  std::int64_t cell(real x) const { return std::int64_t(std::floor(x / cell_size)); }

  void build(const std::vector<Vec3>& position) {
    std::vector<std::pair<std::uint64_t, index_t>> order;
    order.reserve(members.size());
    for (const index_t s : members) {
      const Vec3& x = position[s];
      order.emplace_back(pack(cell(x.x()), cell(x.y()), cell(x.z())), s);
    }
    std::sort(order.begin(), order.end());
    sorted.resize(order.size());
    keys.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      keys[k] = order[k].first;
      sorted[k] = order[k].second;
    }
    std::size_t slots = 16;
    while (slots < 2 * order.size()) slots *= 2;
    mask = slots - 1;
    table_key.assign(slots, empty);
    table_begin.assign(slots, 0);
    table_end.assign(slots, 0);
    for (std::size_t k = 0; k < order.size();) {
      std::size_t e = k;
      while (e < order.size() && keys[e] == keys[k]) ++e;
      std::uint64_t h = hash(keys[k]) & mask;
      while (table_key[h] != empty) h = (h + 1) & mask;
      table_key[h] = keys[k];
      table_begin[h] = index_t(k);
      table_end[h] = index_t(e);
      k = e;
    }
  }

  // Calls f(j) for every member in cell (ix, iy, iz).
  template <class F>
  void for_cell(std::int64_t ix, std::int64_t iy, std::int64_t iz, F&& f) const {
    const std::uint64_t key = pack(ix, iy, iz);
    std::uint64_t h = hash(key) & mask;
    while (table_key[h] != empty) {
      if (table_key[h] == key) {
        for (index_t k = table_begin[h]; k < table_end[h]; ++k) f(sorted[k]);
        return;
      }
      h = (h + 1) & mask;
    }
  }
};

// Largest distance of a rotating plate's points from its rotation centre (0 for walls whose
// geometry does not change when they rotate about their own axis).
real rotation_reach(const Wall& w) {
  const auto* plate = std::get_if<RectangleGeometry>(&w.geometry());
  if (!plate) return 0;
  return (plate->centre - w.torque_centre()).norm() + std::hypot(plate->half_u, plate->half_v);
}

}  // namespace

NeighborList::NeighborList(real skin, std::size_t history_size)
    : skin_(skin), history_size_(history_size) {
  if (!(skin > 0) || !std::isfinite(skin))
    throw InputError(cat("neighbour skin = ", skin, " must be > 0"));
}

bool NeighborList::needs_rebuild(const ParticleSystem& system,
                                 const std::vector<Wall>& walls) const {
  const auto& x = system.spheres.position;
  if (reference_positions_.size() != x.size()) return true;
  const real limit2 = 0.25 * skin_ * skin_;
  const std::ptrdiff_t n = std::ptrdiff_t(x.size());
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved) if (n > parallel_threshold)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if ((x[i] - reference_positions_[i]).squaredNorm() > limit2) moved = 1;
  return moved != 0 || walls_need_rebuild(walls);
}

bool NeighborList::walls_need_rebuild(const std::vector<Wall>& walls) const {
  if (wall_spheres_.size() != walls.size()) return true;
  const real limit2 = 0.25 * skin_ * skin_;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if ((walls[w].displacement() - reference_wall_displacements_[w]).squaredNorm() > limit2)
      return true;
    // A rotating plate sweeps its corners by reach x angle; planes, cylinders and cones that
    // rotate about their own axis keep their geometry.
    const real swept = rotation_reach(walls[w]) *
                       std::abs(walls[w].angle() - reference_wall_angles_[w]);
    if (swept > 0.5 * skin_) return true;
  }
  return false;
}

void NeighborList::build(const ParticleSystem& system, const std::vector<Wall>& walls) {
  const auto& s = system.spheres;
  const std::size_t n = s.size();
  const std::size_t hs = history_size_;

  // --- Levels of doubling radius.
  real r_min = 1e300;
  for (const real r : s.radius) r_min = std::min(r_min, r);
  std::vector<int> level_of(n, 0);
  int n_levels = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const int l = std::max(0, int(std::floor(std::log2(s.radius[i] / r_min) + 1e-12)));
    level_of[i] = l;
    n_levels = std::max(n_levels, l + 1);
  }
  auto levels = std::vector<GridLevel>(std::size_t(n_levels));
  for (std::size_t i = 0; i < n; ++i) {
    GridLevel& g = levels[std::size_t(level_of[i])];
    g.members.push_back(index_t(i));
    g.max_radius = std::max(g.max_radius, s.radius[i]);
  }
  for (auto& g : levels) {
    if (g.members.empty()) continue;
    g.cell_size = 2 * g.max_radius + skin_;
    g.build(s.position);
  }

  // --- Pair search, in contiguous blocks of i so that the result does not depend on threads.
  const std::ptrdiff_t n_blocks = std::max<std::ptrdiff_t>(1, std::ptrdiff_t(n / 2048) + 1);
  auto block_pairs = std::vector<std::vector<std::pair<index_t, index_t>>>(std::size_t(n_blocks));
#pragma omp parallel for schedule(dynamic) if (n_blocks > 1)
  for (std::ptrdiff_t b = 0; b < n_blocks; ++b) {
    auto& out = block_pairs[std::size_t(b)];
    std::vector<index_t> found;
    const std::size_t begin = std::size_t(b) * n / std::size_t(n_blocks);
    const std::size_t end = std::size_t(b + 1) * n / std::size_t(n_blocks);
    for (std::size_t i = begin; i < end; ++i) {
      found.clear();
      const Vec3& xi = s.position[i];
      const real ri = s.radius[i];
      const int li = level_of[i];
      const std::int32_t ci = s.clump[i];
      auto consider = [&](index_t j, bool same_level) {
        if (same_level && j <= i) return;
        if (ci >= 0 && s.clump[j] == ci) return;  // members of one rigid clump never touch
        const real cut = ri + s.radius[j] + skin_;
        if ((s.position[j] - xi).squaredNorm() < cut * cut) found.push_back(j);
      };
      for (int l = li; l < n_levels; ++l) {
        const GridLevel& g = levels[std::size_t(l)];
        if (g.members.empty()) continue;
        const real reach = ri + g.max_radius + skin_;
        const std::int64_t x0 = g.cell(xi.x() - reach), x1 = g.cell(xi.x() + reach);
        const std::int64_t y0 = g.cell(xi.y() - reach), y1 = g.cell(xi.y() + reach);
        const std::int64_t z0 = g.cell(xi.z() - reach), z1 = g.cell(xi.z() + reach);
        const bool same = (l == li);
        for (std::int64_t ix = x0; ix <= x1; ++ix)
          for (std::int64_t iy = y0; iy <= y1; ++iy)
            for (std::int64_t iz = z0; iz <= z1; ++iz)
              g.for_cell(ix, iy, iz, [&](index_t j) { consider(j, same); });
      }
      std::sort(found.begin(), found.end());
      for (const index_t j : found) out.emplace_back(index_t(i), j);
    }
  }

  // --- Concatenate and carry history over from the previous list (pairs sorted by first).
  std::size_t total = 0;
  for (const auto& bp : block_pairs) total += bp.size();
  std::vector<index_t> first, second;
  first.reserve(total);
  second.reserve(total);
  for (const auto& bp : block_pairs)
    for (const auto& [i, j] : bp) {
      first.push_back(i);
      second.push_back(j);
    }
  std::vector<real> history(total * hs, 0.0);
  if (hs > 0 && !first_.empty() && offsets_.size() == n + 1) {
    const std::ptrdiff_t np = std::ptrdiff_t(total);
#pragma omp parallel for schedule(static) if (np > parallel_threshold)
    for (std::ptrdiff_t p = 0; p < np; ++p) {
      const index_t i = first[std::size_t(p)], j = second[std::size_t(p)];
      for (index_t q = offsets_[i]; q < offsets_[i + 1]; ++q)
        if (second_[q] == j) {
          std::copy_n(&history_[q * hs], hs, &history[std::size_t(p) * hs]);
          break;
        }
    }
  }
  first_ = std::move(first);
  second_ = std::move(second);
  history_ = std::move(history);
  offsets_.assign(n + 1, 0);
  for (const index_t i : first_) ++offsets_[i + 1];
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];

  // --- Wall candidates (sorted by sphere index; history merged by a two-pointer walk).
  std::vector<std::vector<index_t>> wall_spheres(walls.size());
  std::vector<std::vector<real>> wall_history(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    auto& list = wall_spheres[w];
    for (std::size_t i = 0; i < n; ++i)
      if (walls[w].contact(s.position[i], s.radius[i], skin_)) list.push_back(index_t(i));
    wall_history[w].assign(list.size() * hs, 0.0);
    if (hs > 0 && w < wall_spheres_.size()) {
      const auto& old = wall_spheres_[w];
      std::size_t k_old = 0;
      for (std::size_t k = 0; k < list.size(); ++k) {
        while (k_old < old.size() && old[k_old] < list[k]) ++k_old;
        if (k_old < old.size() && old[k_old] == list[k])
          std::copy_n(&wall_history_[w][k_old * hs], hs, &wall_history[w][k * hs]);
      }
    }
  }
  wall_spheres_ = std::move(wall_spheres);
  wall_history_ = std::move(wall_history);

  reference_positions_ = s.position;
  reference_wall_displacements_.resize(walls.size());
  reference_wall_angles_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    reference_wall_displacements_[w] = walls[w].displacement();
    reference_wall_angles_[w] = walls[w].angle();
  }
  ++n_builds_;
}

NeighborList::State NeighborList::state() const {
  return State{first_,         second_,          history_,
               wall_spheres_,  wall_history_,    reference_positions_,
               reference_wall_displacements_, reference_wall_angles_};
}

void NeighborList::set_state(State st) {
  first_ = std::move(st.first);
  second_ = std::move(st.second);
  history_ = std::move(st.history);
  wall_spheres_ = std::move(st.wall_spheres);
  wall_history_ = std::move(st.wall_history);
  reference_positions_ = std::move(st.reference_positions);
  reference_wall_displacements_ = std::move(st.reference_wall_displacements);
  reference_wall_angles_ = std::move(st.reference_wall_angles);
  const std::size_t n = reference_positions_.size();
  offsets_.assign(n + 1, 0);
  for (const index_t i : first_) ++offsets_[i + 1];
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
}

std::size_t NeighborList::memory_bytes() const {
  std::size_t b = first_.capacity() * sizeof(index_t) * 2 + history_.capacity() * sizeof(real) +
                  offsets_.capacity() * sizeof(index_t) +
                  reference_positions_.capacity() * sizeof(Vec3);
  for (const auto& w : wall_spheres_) b += w.capacity() * sizeof(index_t);
  for (const auto& w : wall_history_) b += w.capacity() * sizeof(real);
  return b;
}

}  // namespace dem
