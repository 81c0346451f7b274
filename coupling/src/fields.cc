#include "coupling/fields.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/core/error.h"
#include "dem/integrate/simulation.h"

namespace coupling {

namespace {

constexpr double pi = 3.14159265358979323846;

std::string text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Cell index range [lo, hi] along axis d covering the interval [a, b] (clamped to the grid).
void cell_range(const Grid& g, int d, double a, double b, int& lo, int& hi) {
  const double h = g.spacing(d);
  lo = std::max(0, int(std::floor((a - g.lower[d]) / h)));
  hi = std::min(g.n[d] - 1, int(std::floor((b - g.lower[d]) / h)));
}

// Deposits `amount` (a scalar per component) at point x with the renormalised truncated
// Gaussian; returns false if nothing of the grid is in reach and x is outside the grid.
template <class Add>
bool deposit(const Grid& g, const CoarseGraining& k, const dem::Vec3& x, Add&& add,
             std::vector<std::pair<std::size_t, double>>& scratch) {
  const double cut = k.cutoff_widths * k.width;
  int lo[3], hi[3];
  for (int d = 0; d < 3; ++d) cell_range(g, d, x[d] - cut, x[d] + cut, lo[d], hi[d]);
  scratch.clear();
  double sum = 0;
  const double inv2w2 = 1.0 / (2 * k.width * k.width);
  const double shift = std::exp(-cut * cut * inv2w2);  // kernel continuous at the cutoff
  for (int kk = lo[2]; kk <= hi[2]; ++kk)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const double r2 = (g.centre(i, j, kk) - x).squaredNorm();
        if (r2 > cut * cut) continue;
        const double w = std::exp(-r2 * inv2w2) - shift;
        if (!(w > 0)) continue;
        scratch.emplace_back(g.index(i, j, kk), w);
        sum += w;
      }
  if (scratch.empty() || !(sum > 0)) {
    for (int d = 0; d < 3; ++d)
      if (x[d] < g.lower[d] || x[d] > g.upper[d]) return false;
    int c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp(int(std::floor((x[d] - g.lower[d]) / g.spacing(d))), 0, g.n[d] - 1);
    add(g.index(c[0], c[1], c[2]), 1.0 / g.cell_volume());
    return true;
  }
  const double norm = 1.0 / (sum * g.cell_volume());
  for (const auto& [cell, w] : scratch) add(cell, w * norm);
  return true;
}

void check_kernel(const CoarseGraining& k) {
  if (!(k.width > 0) || !std::isfinite(k.width))
    throw dem::InputError("coarse graining: kernel width w = " + text(k.width) + " m must be > 0");
  if (!(k.cutoff_widths >= 1) || !std::isfinite(k.cutoff_widths))
    throw dem::InputError("coarse graining: cutoff = " + text(k.cutoff_widths) +
                          " widths must be >= 1");
}

}  // namespace

void Grid::validate() const {
  const char* axis[] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    if (!(upper[d] > lower[d]) || !std::isfinite(upper[d] - lower[d]))
      throw dem::InputError(std::string("grid: upper ") + axis[d] + " = " + text(upper[d]) +
                            " m must exceed lower " + axis[d] + " = " + text(lower[d]) + " m");
    if (n[d] < 1)
      throw dem::InputError(std::string("grid: cells along ") + axis[d] + " = " +
                            std::to_string(n[d]) + " must be >= 1");
  }
}

dem::Vec3 Grid::centre(int i, int j, int k) const {
  return dem::Vec3(lower[0] + (i + 0.5) * spacing(0), lower[1] + (j + 0.5) * spacing(1),
                   lower[2] + (k + 0.5) * spacing(2));
}

double CoarseGrainedFields::grid_volume() const {
  double s = 0;
  for (const double f : solid_fraction) s += f;
  return s * grid.cell_volume();
}

double CoarseGrainedFields::mean_solid_fraction(const dem::Vec3& lo, const dem::Vec3& hi) const {
  double s = 0;
  std::size_t n = 0;
  for (int k = 0; k < grid.n[2]; ++k)
    for (int j = 0; j < grid.n[1]; ++j)
      for (int i = 0; i < grid.n[0]; ++i) {
        const dem::Vec3 c = grid.centre(i, j, k);
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) {
          s += solid_fraction[grid.index(i, j, k)];
          ++n;
        }
      }
  return n ? s / double(n) : 0.0;
}

double CoarseGrainedFields::solid_fraction_at(const dem::Vec3& x) const {
  // Per axis: the two neighbouring centres and the weight of the upper one (clamped to [0, 1]).
  std::array<int, 3> lo{};
  std::array<double, 3> t{};
  for (int d = 0; d < 3; ++d) {
    const double u = (x[d] - grid.lower[d]) / grid.spacing(d) - 0.5;  // in units of cells from centre 0
    const int last = grid.n[d] - 1;
    if (last == 0 || u <= 0) {
      lo[d] = 0;
      t[d] = 0;
    } else if (u >= last) {
      lo[d] = last - 1;
      t[d] = 1;
    } else {
      lo[d] = std::min(int(std::floor(u)), last - 1);
      t[d] = u - lo[d];
    }
  }
  double value = 0;
  for (int c = 0; c < 8; ++c) {
    std::array<int, 3> idx{};
    double w = 1;
    for (int d = 0; d < 3; ++d) {
      const int up = (c >> d) & 1;
      idx[d] = std::min(lo[d] + up, grid.n[d] - 1);
      w *= up ? t[d] : 1 - t[d];
    }
    if (w != 0) value += w * solid_fraction[grid.index(idx[0], idx[1], idx[2])];
  }
  return value;
}

std::vector<double> sample_solid_fraction(const CoarseGrainedFields& fields, const Grid& target) {
  target.validate();
  std::vector<double> phi(target.size());
  for (int k = 0; k < target.n[2]; ++k)
    for (int j = 0; j < target.n[1]; ++j)
      for (int i = 0; i < target.n[0]; ++i)
        phi[target.index(i, j, k)] = fields.solid_fraction_at(target.centre(i, j, k));
  return phi;
}

std::vector<SolidSphere> solid_spheres(const dem::Simulation& sim) {
  const auto& ps = sim.system();
  const auto& s = ps.spheres;
  std::vector<SolidSphere> out(s.size());
  std::vector<double> member_r3(ps.n_clumps(), 0.0);
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.clump[i] >= 0) member_r3[std::size_t(s.clump[i])] += std::pow(s.radius[i], 3);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double r = s.radius[i];
    double volume = 4.0 / 3.0 * pi * r * r * r;
    if (s.clump[i] >= 0) {
      const std::size_t c = std::size_t(s.clump[i]);
      const double density = ps.materials()[s.material[i]].density * ps.density_scale();
      volume = ps.clumps.mass[c] / density * std::pow(r, 3) / member_r3[c];
    }
    out[i] = {s.position[i], r, volume};
  }
  return out;
}

CoarseGrainedFields coarse_grain(const std::vector<SolidSphere>& spheres, const Grid& grid,
                                 const CoarseGraining& kernel) {
  grid.validate();
  check_kernel(kernel);
  CoarseGrainedFields out;
  out.grid = grid;
  out.solid_fraction.assign(grid.size(), 0.0);
  out.stress.assign(grid.size(), std::array<double, 6>{{0, 0, 0, 0, 0, 0}});
  std::vector<std::pair<std::size_t, double>> scratch;
  for (const auto& p : spheres) {
    const bool hit = deposit(grid, kernel, p.centre,
                             [&](std::size_t c, double w) { out.solid_fraction[c] += p.volume * w; },
                             scratch);
    (hit ? out.particle_volume : out.lost_volume) += p.volume;
  }
  return out;
}

CoarseGrainedFields coarse_grain(const dem::Simulation& sim, const Grid& grid,
                                 const CoarseGraining& kernel) {
  CoarseGrainedFields out = coarse_grain(solid_spheres(sim), grid, kernel);
  const auto& ps = sim.system();
  const auto& s = ps.spheres;
  auto body_centre = [&](std::size_t sphere) {
    return s.clump[sphere] >= 0 ? ps.clumps.position[std::size_t(s.clump[sphere])] : s.position[sphere];
  };
  std::vector<std::pair<std::size_t, double>> scratch;
  constexpr int samples = 8;
  for (const auto& c : sim.contacts()) {
    const dem::Vec3 force = c.normal_force * c.normal + c.tangential_force;  // on body i
    const dem::Vec3 xi = body_centre(c.sphere_i);
    const dem::Vec3 xj = c.sphere_j >= 0 ? body_centre(std::size_t(c.sphere_j)) : c.point;
    const dem::Vec3 l = xi - xj;  // from j to i: f . l > 0 in compression
    if (c.sphere_j >= 0 && s.clump[c.sphere_i] >= 0 && s.clump[c.sphere_i] == s.clump[c.sphere_j])
      continue;
    const std::array<double, 6> fl = {{force[0] * l[0],
                                      force[1] * l[1],
                                      force[2] * l[2],
                                      0.5 * (force[1] * l[2] + force[2] * l[1]),
                                      0.5 * (force[0] * l[2] + force[2] * l[0]),
                                      0.5 * (force[0] * l[1] + force[1] * l[0])}};
    for (int m = 0; m < samples; ++m) {
      const dem::Vec3 x = xj + ((m + 0.5) / samples) * l;
      deposit(grid, kernel, x,
              [&](std::size_t cell, double w) {
                for (int a = 0; a < 6; ++a) out.stress[cell][a] += fl[a] * w / samples;
              },
              scratch);
    }
  }
  return out;
}

namespace {

struct Box {
  dem::Vec3 lo, hi;
};

double solid_fraction_of_box(const Box& b, const std::vector<const SolidSphere*>& candidates,
                             int depth, std::vector<std::vector<const SolidSphere*>>& stack) {
  // Keep only the spheres that reach the box; stop early if one contains it.
  std::vector<const SolidSphere*>& here = stack[std::size_t(depth)];
  here.clear();
  for (const SolidSphere* s : candidates) {
    const dem::Vec3 nearest = s->centre.cwiseMax(b.lo).cwiseMin(b.hi);
    const double r2 = s->radius * s->radius;
    if ((nearest - s->centre).squaredNorm() >= r2) continue;
    const dem::Vec3 far = ((s->centre - b.lo).cwiseAbs()).cwiseMax((s->centre - b.hi).cwiseAbs());
    if (far.squaredNorm() <= r2) return 1.0;
    here.push_back(s);
  }
  if (here.empty()) return 0.0;
  if (depth + 1 == int(stack.size())) {
    const dem::Vec3 c = 0.5 * (b.lo + b.hi);
    for (const SolidSphere* s : here)
      if ((c - s->centre).squaredNorm() < s->radius * s->radius) return 1.0;
    return 0.0;
  }
  const dem::Vec3 mid = 0.5 * (b.lo + b.hi);
  double sum = 0;
  const std::vector<const SolidSphere*> mine = here;  // the next level reuses stack[depth + 1]
  for (int o = 0; o < 8; ++o) {
    Box child;
    for (int d = 0; d < 3; ++d) {
      const bool upper = (o >> d) & 1;
      child.lo[d] = upper ? mid[d] : b.lo[d];
      child.hi[d] = upper ? b.hi[d] : mid[d];
    }
    sum += solid_fraction_of_box(child, mine, depth + 1, stack);
  }
  return sum / 8;
}

}  // namespace

std::vector<double> phase_image(const std::vector<SolidSphere>& spheres, const Grid& grid,
                                int max_depth) {
  grid.validate();
  if (max_depth < 0 || max_depth > 10)
    throw dem::InputError("phase image: sub-sampling depth " + std::to_string(max_depth) +
                          " must be in [0, 10]");
  // Candidate spheres of every cell (bounding-box overlap).
  std::vector<std::vector<const SolidSphere*>> cell_spheres(grid.size());
  for (const auto& s : spheres) {
    if (!(s.radius > 0)) throw dem::InputError("phase image: a sphere radius must be > 0");
    int lo[3], hi[3];
    for (int d = 0; d < 3; ++d) cell_range(grid, d, s.centre[d] - s.radius, s.centre[d] + s.radius, lo[d], hi[d]);
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) cell_spheres[grid.index(i, j, k)].push_back(&s);
  }
  std::vector<double> out(grid.size(), 0.0);
  std::vector<std::vector<const SolidSphere*>> stack(std::size_t(max_depth) + 1);
  for (int k = 0; k < grid.n[2]; ++k)
    for (int j = 0; j < grid.n[1]; ++j)
      for (int i = 0; i < grid.n[0]; ++i) {
        const std::size_t c = grid.index(i, j, k);
        if (cell_spheres[c].empty()) continue;
        const dem::Vec3 centre = grid.centre(i, j, k);
        const dem::Vec3 half(0.5 * grid.spacing(0), 0.5 * grid.spacing(1), 0.5 * grid.spacing(2));
        out[c] = solid_fraction_of_box({centre - half, centre + half}, cell_spheres[c], 0, stack);
      }
  return out;
}

std::vector<double> conductivity_image(const std::vector<double>& f, double sigma_s,
                                       double sigma_p, VoxelMixing mixing) {
  if (!(sigma_s > 0) || !std::isfinite(sigma_s) || !(sigma_p > 0) || !std::isfinite(sigma_p))
    throw dem::InputError("conductivity image: solid conductivity " + text(sigma_s) +
                          " S/m and pore conductivity " + text(sigma_p) +
                          " S/m must be finite and > 0");
  std::vector<double> out(f.size());
  for (std::size_t c = 0; c < f.size(); ++c) {
    const double x = f[c];
    if (!(x >= 0 && x <= 1 + 1e-12))
      throw dem::InputError("conductivity image: voxel " + std::to_string(c) +
                            " has solid fraction " + text(x) + ", expected [0, 1]");
    switch (mixing) {
      case VoxelMixing::arithmetic: out[c] = x * sigma_s + (1 - x) * sigma_p; break;
      case VoxelMixing::harmonic: out[c] = 1.0 / (x / sigma_s + (1 - x) / sigma_p); break;
      case VoxelMixing::threshold: out[c] = x >= 0.5 ? sigma_s : sigma_p; break;
    }
  }
  return out;
}

void DensityConductivityLaw::validate() const {
  if (!(reference_conductivity > 0) || !(floor_conductivity > 0) || !(exponent > 0) ||
      !(critical_fraction >= 0) || !(reference_fraction > critical_fraction) ||
      !(reference_fraction <= 1))
    throw dem::InputError("sigma(phi) law: need sigma_0 = " + text(reference_conductivity) +
                          " > 0, floor = " + text(floor_conductivity) + " > 0, t = " +
                          text(exponent) + " > 0 and 0 <= phi_c = " + text(critical_fraction) +
                          " < phi_ref = " + text(reference_fraction) + " <= 1");
}

double DensityConductivityLaw::operator()(double phi) const {
  if (!(phi > critical_fraction)) return floor_conductivity;
  const double s = reference_conductivity *
                   std::pow((phi - critical_fraction) / (reference_fraction - critical_fraction), exponent);
  return std::max(s, floor_conductivity);
}

}  // namespace coupling
