#include "dem/scenes/grain_feed.h"

#include <cmath>
#include <limits>

#include "dem/core/error.h"
#include "dem/particles/insertion.h"

namespace dem {

ClumpTemplate scaled_template(const ClumpTemplate& t, real s) {
  if (!(s > 0)) throw InputError(cat("clump scale factor ", s, " must be > 0"));
  ClumpTemplate out = t;
  for (auto& m : out.members) {
    m.centre *= s;
    m.radius *= s;
  }
  out.volume *= s * s * s;
  out.principal_inertia *= s * s * s * s * s;
  out.bounding_radius *= s;
  return out;
}

real equivalent_diameter(const ClumpTemplate& t) { return std::cbrt(6 * t.volume / pi); }

GrainFeeder::GrainFeeder(const std::vector<ClumpTemplate>& library, std::vector<GrainSpec> grains,
                         const FeedArea& area, std::uint64_t seed, real spacing_factor)
    : grains_(std::move(grains)), area_(area), rng_(seed) {
  if (library.empty()) throw InputError("grain feeder: the shape library is empty");
  if (!(spacing_factor >= 1)) throw InputError(cat("grain feeder: spacing factor ", spacing_factor, " must be >= 1"));
  scaled_.reserve(grains_.size());
  for (std::size_t k = 0; k < grains_.size(); ++k) {
    const GrainSpec& g = grains_[k];
    if (g.shape >= library.size())
      throw InputError(cat("grain ", k, ": shape index ", g.shape, " but the library has ",
                           library.size(), " shapes"));
    if (!(g.diameter > 0)) throw InputError(cat("grain ", k, ": diameter ", g.diameter, " must be > 0"));
    const ClumpTemplate& t = library[g.shape];
    scaled_.push_back(scaled_template(t, g.diameter / equivalent_diameter(t)));
    bound_ = std::max(bound_, scaled_.back().bounding_radius);
  }
  const real spacing = 2 * bound_ * spacing_factor;
  jitter_ = 0.5 * (spacing - 2 * bound_);
  if (area.shape == FeedArea::Shape::disc) {
    const real reach = area.radius - bound_ - jitter_;
    const int n = reach > 0 ? int(std::floor(reach / spacing)) : -1;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        if (std::hypot(i * spacing, j * spacing) <= reach)
          sites_.push_back({area.centre_x + i * spacing, area.centre_y + j * spacing});
  } else {
    const int nx = int(std::floor(2 * area.half_x / spacing)), ny = int(std::floor(2 * area.half_y / spacing));
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        sites_.push_back({area.centre_x - 0.5 * nx * spacing + (i + 0.5) * spacing,
                          area.centre_y - 0.5 * ny * spacing + (j + 0.5) * spacing});
  }
  if (sites_.empty() && !grains_.empty())
    throw InputError(cat("grain feeder: not one grain of bounding diameter ", 2 * bound_,
                         " m fits the feed area; enlarge the container"));
}

std::size_t GrainFeeder::layers_needed() const {
  return sites_.empty() ? 0 : (grains_.size() + sites_.size() - 1) / sites_.size();
}

std::size_t GrainFeeder::insert_layer(ParticleSystem& system, real z_bottom, const Vec3& velocity) {
  auto uniform = [&] { return real(rng_() >> 11) * (1.0 / 9007199254740992.0); };
  std::size_t n = 0;
  for (const auto& site : sites_) {
    if (done()) break;
    const GrainSpec& g = grains_[next_];
    const Vec3 x(site.first + jitter_ * (2 * uniform() - 1), site.second + jitter_ * (2 * uniform() - 1),
                 z_bottom + bound_);
    system.add_clump(scaled_[next_], g.shape, x, random_rotation(rng_), g.material, velocity);
    classes_.push_back(g.class_id);
    ++next_;
    ++n;
  }
  return n;
}

std::size_t GrainFeeder::insert_rain(ParticleSystem& system, real z_bottom, real z_top,
                                     int max_tries, const Vec3& velocity, std::size_t max_grains) {
  if (!(z_top > z_bottom)) throw InputError(cat("grain feeder: rain slot top ", z_top, " m must be above its bottom ", z_bottom, " m"));
  if (max_tries < 1) throw InputError(cat("grain feeder: max_tries = ", max_tries, " must be >= 1"));
  auto uniform = [&] { return real(rng_() >> 11) * (1.0 / 9007199254740992.0); };
  // Member spheres placed by this call (world frame) with the bounding sphere of their grain.
  std::vector<Vec3> placed_centre;
  std::vector<real> placed_radius;
  std::vector<std::pair<Vec3, real>> placed_bound;  // grain centre, bounding radius
  std::vector<std::size_t> first;                   // first member of each placed grain
  std::vector<Vec3> trial;
  std::size_t n = 0;
  const bool disc = area_.shape == FeedArea::Shape::disc;
  // Spheres already in the system that reach into the slot: a trial must not overlap them
  // either (a real free-space test, so the slot need not be empty).
  std::vector<Vec3> present_centre;
  std::vector<real> present_radius;
  {
    const auto& s = system.spheres;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.position[i].z() + s.radius[i] > z_bottom && s.position[i].z() - s.radius[i] < z_top) {
        present_centre.push_back(s.position[i]);
        present_radius.push_back(s.radius[i]);
      }
  }
  while (!done() && n < max_grains) {
    const ClumpTemplate& t = scaled_[next_];
    const real b = t.bounding_radius;
    bool ok = false;
    Vec3 x;
    Quat q;
    for (int attempt = 0; attempt < max_tries && !ok; ++attempt) {
      q = random_rotation(rng_);
      const Mat3 r = q.normalized().toRotationMatrix();
      if (disc) {
        const real rho = area_.radius * std::sqrt(uniform()), phi = 2 * pi * uniform();
        x = Vec3(area_.centre_x + rho * std::cos(phi), area_.centre_y + rho * std::sin(phi), 0);
      } else {
        x = Vec3(area_.centre_x + area_.half_x * (2 * uniform() - 1),
                 area_.centre_y + area_.half_y * (2 * uniform() - 1), 0);
      }
      // z: uniform over the heights that keep the grain inside the slot.
      real lo = 1e300, hi = -1e300;
      trial.clear();
      for (const auto& m : t.members) {
        const Vec3 c = r * m.centre;
        trial.push_back(c);
        lo = std::min(lo, c.z() - m.radius);
        hi = std::max(hi, c.z() + m.radius);
      }
      const real z_min = z_bottom - lo, z_max = z_top - hi;
      if (!(z_max >= z_min)) continue;
      x.z() = z_min + (z_max - z_min) * uniform();
      ok = true;
      for (std::size_t k = 0; k < t.members.size() && ok; ++k) {
        const Vec3 c = x + trial[k];
        const real rad = t.members[k].radius;
        if (disc) {
          ok = std::hypot(c.x() - area_.centre_x, c.y() - area_.centre_y) + rad <= area_.radius;
        } else {
          ok = std::abs(c.x() - area_.centre_x) + rad <= area_.half_x &&
               std::abs(c.y() - area_.centre_y) + rad <= area_.half_y;
        }
      }
      for (std::size_t i = 0; i < present_centre.size() && ok; ++i) {
        const real reach = present_radius[i] + b;
        if ((present_centre[i] - x).squaredNorm() >= reach * reach) continue;
        for (std::size_t k = 0; k < t.members.size() && ok; ++k) {
          const real s = present_radius[i] + t.members[k].radius;
          ok = (present_centre[i] - (x + trial[k])).squaredNorm() >= s * s;
        }
      }
      for (std::size_t g = 0; g < placed_bound.size() && ok; ++g) {
        const real reach = placed_bound[g].second + b;
        if ((placed_bound[g].first - x).squaredNorm() >= reach * reach) continue;
        const std::size_t end = g + 1 < first.size() ? first[g + 1] : placed_centre.size();
        for (std::size_t i = first[g]; i < end && ok; ++i)
          for (std::size_t k = 0; k < t.members.size() && ok; ++k) {
            const real s = placed_radius[i] + t.members[k].radius;
            ok = (placed_centre[i] - (x + trial[k])).squaredNorm() >= s * s;
          }
      }
    }
    if (!ok) break;
    first.push_back(placed_centre.size());
    placed_bound.push_back({x, b});
    for (std::size_t k = 0; k < t.members.size(); ++k) {
      placed_centre.push_back(x + trial[k]);
      placed_radius.push_back(t.members[k].radius);
    }
    system.add_clump(t, grains_[next_].shape, x, q, grains_[next_].material, velocity);
    classes_.push_back(grains_[next_].class_id);
    ++next_;
    ++n;
  }
  return n;
}

real GrainFeeder::total_mass(const MaterialTable& materials) const {
  real m = 0;
  for (std::size_t k = 0; k < grains_.size(); ++k)
    m += materials[grains_[k].material].density * scaled_[k].volume;
  return m;
}

real highest_sphere_top(const ParticleSystem& system) {
  real top = -std::numeric_limits<real>::infinity();
  const auto& s = system.spheres;
  for (std::size_t i = 0; i < s.size(); ++i) top = std::max(top, s.position[i].z() + s.radius[i]);
  return top;
}

}  // namespace dem
