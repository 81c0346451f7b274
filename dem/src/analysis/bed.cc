#include "dem/analysis/bed.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/core/error.h"
#include "dem/io/csv_writer.h"
#include "dem/io/vtk_writer.h"

namespace dem::analysis {

BedRegion BedRegion::cylinder(real diameter, real floor_z, real cx, real cy) {
  if (!(diameter > 0)) throw InputError(cat("bed region: diameter = ", diameter, " m must be > 0"));
  BedRegion r;
  r.shape = Shape::cylinder;
  r.centre_x = cx;
  r.centre_y = cy;
  r.radius = 0.5 * diameter;
  r.x_min = cx - r.radius;
  r.x_max = cx + r.radius;
  r.y_min = cy - r.radius;
  r.y_max = cy + r.radius;
  r.floor_z = floor_z;
  return r;
}

BedRegion BedRegion::box(real x_min, real x_max, real y_min, real y_max, real floor_z) {
  if (!(x_max > x_min) || !(y_max > y_min))
    throw InputError(cat("bed region: box [", x_min, ", ", x_max, "] x [", y_min, ", ", y_max,
                         "] m is empty"));
  BedRegion r;
  r.shape = Shape::box;
  r.x_min = x_min;
  r.x_max = x_max;
  r.y_min = y_min;
  r.y_max = y_max;
  r.centre_x = 0.5 * (x_min + x_max);
  r.centre_y = 0.5 * (y_min + y_max);
  r.floor_z = floor_z;
  return r;
}

real BedRegion::area() const {
  return shape == Shape::cylinder ? pi * radius * radius : (x_max - x_min) * (y_max - y_min);
}

bool BedRegion::contains(real x, real y) const {
  if (shape == Shape::cylinder) {
    const real dx = x - centre_x, dy = y - centre_y;
    return dx * dx + dy * dy <= radius * radius;
  }
  return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
}

std::vector<index_t> body_of_sphere(const ParticleSystem& system) {
  const SphereArrays& s = system.spheres;
  std::vector<index_t> body(s.size());
  index_t next_free = index_t(system.n_clumps());
  for (std::size_t i = 0; i < s.size(); ++i)
    body[i] = s.clump[i] >= 0 ? index_t(s.clump[i]) : next_free++;
  return body;
}

namespace {

// Per body: centre, real mass, solid volume, one material (for the density).
struct BodyInfo {
  Vec3 centre;
  real mass, volume;
};

std::vector<BodyInfo> bodies(const ParticleSystem& system) {
  std::vector<BodyInfo> out;
  out.reserve(system.n_bodies());
  const auto& c = system.clumps;
  const auto& s = system.spheres;
  const real scale = system.density_scale();
  for (std::size_t k = 0; k < c.size(); ++k) {
    const real rho = system.materials()[s.material[c.first_member[k]]].density * scale;
    out.push_back({c.position[k], c.mass[k] / scale, c.mass[k] / rho});
  }
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.clump[i] < 0) out.push_back({s.position[i], s.body_mass[i] / scale, sphere_volume(s.radius[i])});
  return out;
}

// Volume of the part of a sphere of radius r below the height t above its bottom.
real cap_below(real t, real r) {
  t = std::clamp(t, real(0), 2 * r);
  return pi * t * t * (3 * r - t) / 3;
}

}  // namespace

real sphere_slab_volume(real z, real r, real a, real b) {
  if (b <= a) return 0;
  return cap_below(b - (z - r), r) - cap_below(a - (z - r), r);
}

BedHeight measure_bed_height(const ParticleSystem& system, const BedRegion& region,
                             real cell_size) {
  if (!(cell_size > 0)) throw InputError(cat("bed height: cell size = ", cell_size, " m must be > 0"));
  const std::size_t nx = std::max<std::size_t>(1, std::size_t(std::ceil((region.x_max - region.x_min) / cell_size)));
  const std::size_t ny = std::max<std::size_t>(1, std::size_t(std::ceil((region.y_max - region.y_min) / cell_size)));
  const real lowest = -std::numeric_limits<real>::infinity();
  std::vector<real> top(nx * ny, lowest);
  std::vector<char> inside(nx * ny, 0);
  for (std::size_t iy = 0; iy < ny; ++iy)
    for (std::size_t ix = 0; ix < nx; ++ix)
      inside[iy * nx + ix] = region.contains(region.x_min + (ix + 0.5) * cell_size,
                                             region.y_min + (iy + 0.5) * cell_size);
  BedHeight h;
  const SphereArrays& s = system.spheres;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3& x = s.position[i];
    if (!region.contains(x.x(), x.y())) continue;
    const real t = x.z() + s.radius[i] - region.floor_z;
    h.max_height = std::max(h.max_height, t);
    const real fx = (x.x() - region.x_min) / cell_size, fy = (x.y() - region.y_min) / cell_size;
    if (fx < 0 || fy < 0) continue;
    const std::size_t ix = std::min(nx - 1, std::size_t(fx)), iy = std::min(ny - 1, std::size_t(fy));
    const std::size_t cell = iy * nx + ix;
    if (inside[cell]) top[cell] = std::max(top[cell], t);
  }
  real sum = 0;
  h.min_cell_height = std::numeric_limits<real>::infinity();
  for (std::size_t k = 0; k < top.size(); ++k) {
    if (!inside[k] || top[k] == lowest) continue;
    ++h.cells;
    sum += top[k];
    h.cell_heights.push_back(top[k]);
    h.min_cell_height = std::min(h.min_cell_height, top[k]);
    h.max_cell_height = std::max(h.max_cell_height, top[k]);
  }
  if (h.cells == 0) {
    h.min_cell_height = 0;
    return h;
  }
  std::sort(h.cell_heights.begin(), h.cell_heights.end());
  h.mean_top_height = sum / real(h.cells);
  return h;
}

real BedHeight::percentile(real p) const {
  if (!(p >= 0 && p <= 100)) throw InputError(cat("bed height: percentile ", p, " must lie in [0, 100]"));
  if (cell_heights.empty()) return 0;
  const real rank = p / 100 * real(cell_heights.size() - 1);
  const std::size_t lo = std::size_t(std::floor(rank));
  const std::size_t hi = std::min(cell_heights.size() - 1, lo + 1);
  const real f = rank - real(lo);
  return (1 - f) * cell_heights[lo] + f * cell_heights[hi];
}

TopPlane TopPlane::parse(const std::string& name, real percentile) {
  TopPlane t;
  if (name == "mean") t.kind = Kind::mean;
  else if (name == "percentile") t.kind = Kind::percentile;
  else throw InputError(cat("top plane '", name, "': expected mean or percentile"));
  if (!(percentile >= 0 && percentile <= 100))
    throw InputError(cat("top plane: percentile ", percentile, " must lie in [0, 100]"));
  t.percentile = percentile;
  return t;
}

std::string TopPlane::describe() const {
  return kind == Kind::mean ? std::string("mean") : cat("percentile ", percentile);
}

real top_plane_height(const BedHeight& height, const TopPlane& plane) {
  return plane.kind == TopPlane::Kind::mean ? height.mean_top_height : height.percentile(plane.percentile);
}

real bed_mass(const ParticleSystem& system, const BedRegion& region) {
  real m = 0;
  for (const auto& b : bodies(system))
    if (region.contains(b.centre.x(), b.centre.y())) m += b.mass;
  return m;
}

std::vector<Layer> layer_solid_fraction(const ParticleSystem& system, const BedRegion& region,
                                        real thickness, int n_layers, int columns) {
  if (!(thickness > 0) || n_layers < 1 || columns < 2)
    throw InputError(cat("layer analysis: thickness = ", thickness, " m, layers = ", n_layers,
                         ", columns = ", columns, " (need > 0, >= 1, >= 2)"));
  std::vector<Layer> layers(static_cast<std::size_t>(n_layers));
  for (int k = 0; k < n_layers; ++k) {
    layers[std::size_t(k)].z_bottom = k * thickness;
    layers[std::size_t(k)].z_top = (k + 1) * thickness;
    layers[std::size_t(k)].solid_volume = 0;
    layers[std::size_t(k)].contact_density = 0;
  }
  const SphereArrays& s = system.spheres;
  const real z0 = region.floor_z;
  auto add_sphere = [&](std::size_t i, real weight) {
    const real z = s.position[i].z() - z0, r = s.radius[i];
    const int k0 = std::max(0, int(std::floor((z - r) / thickness)));
    const int k1 = std::min(n_layers - 1, int(std::floor((z + r) / thickness)));
    for (int k = k0; k <= k1; ++k) {
      Layer& l = layers[std::size_t(k)];
      l.solid_volume += weight * sphere_slab_volume(z, r, l.z_bottom, l.z_top);
    }
  };
  // Free spheres.
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.clump[i] < 0 && region.contains(s.position[i].x(), s.position[i].y())) add_sphere(i, 1);
  // Clumps.
  const auto& c = system.clumps;
  const real scale = system.density_scale();
  std::vector<std::pair<real, real>> chords;
  std::vector<real> column_volume(static_cast<std::size_t>(n_layers));
  for (std::size_t q = 0; q < c.size(); ++q) {
    if (!region.contains(c.position[q].x(), c.position[q].y())) continue;
    const index_t first = c.first_member[q], end = first + c.n_members[q];
    bool overlapping = false;
    for (index_t a = first; a < end && !overlapping; ++a)
      for (index_t b = a + 1; b < end; ++b)
        if ((s.position[a] - s.position[b]).norm() < s.radius[a] + s.radius[b]) {
          overlapping = true;
          break;
        }
    if (!overlapping) {
      for (index_t a = first; a < end; ++a) add_sphere(a, 1);
      continue;
    }
    // Union of the members on vertical columns.
    real x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
    for (index_t a = first; a < end; ++a) {
      x_lo = std::min(x_lo, s.position[a].x() - s.radius[a]);
      x_hi = std::max(x_hi, s.position[a].x() + s.radius[a]);
      y_lo = std::min(y_lo, s.position[a].y() - s.radius[a]);
      y_hi = std::max(y_hi, s.position[a].y() + s.radius[a]);
    }
    const real hx = (x_hi - x_lo) / columns, hy = (y_hi - y_lo) / columns;
    std::fill(column_volume.begin(), column_volume.end(), 0.0);
    real total = 0;
    for (int ix = 0; ix < columns; ++ix)
      for (int iy = 0; iy < columns; ++iy) {
        const real x = x_lo + (ix + 0.5) * hx, y = y_lo + (iy + 0.5) * hy;
        chords.clear();
        for (index_t a = first; a < end; ++a) {
          const real dx = x - s.position[a].x(), dy = y - s.position[a].y();
          const real h2 = s.radius[a] * s.radius[a] - dx * dx - dy * dy;
          if (h2 <= 0) continue;
          const real h = std::sqrt(h2), z = s.position[a].z() - z0;
          chords.push_back({z - h, z + h});
        }
        if (chords.empty()) continue;
        std::sort(chords.begin(), chords.end());
        // Merge, then intersect each merged interval with the layers.
        real lo = chords[0].first, hi = chords[0].second;
        auto flush = [&](real a, real b) {
          total += b - a;
          const int k0 = std::max(0, int(std::floor(a / thickness)));
          const int k1 = std::min(n_layers - 1, int(std::floor(b / thickness)));
          for (int k = k0; k <= k1; ++k) {
            const real l0 = std::max(a, k * thickness), l1 = std::min(b, (k + 1) * thickness);
            if (l1 > l0) column_volume[std::size_t(k)] += l1 - l0;
          }
        };
        for (std::size_t m = 1; m < chords.size(); ++m) {
          if (chords[m].first <= hi) {
            hi = std::max(hi, chords[m].second);
          } else {
            flush(lo, hi);
            lo = chords[m].first;
            hi = chords[m].second;
          }
        }
        flush(lo, hi);
      }
    if (total <= 0) continue;
    const real rho = system.materials()[s.material[first]].density * scale;
    const real union_volume = c.mass[q] / rho;
    const real factor = union_volume / total;  // = 1 / (hx hy) up to the quadrature error
    for (int k = 0; k < n_layers; ++k)
      layers[std::size_t(k)].solid_volume += factor * column_volume[std::size_t(k)];
  }
  const real layer_volume = region.area() * thickness;
  for (auto& l : layers) l.solid_fraction = l.solid_volume / layer_volume;
  return layers;
}

ContactStatistics contact_statistics(const ParticleSystem& system,
                                     const std::vector<ContactRecord>& contacts,
                                     const std::vector<int>& body_class, int n_classes,
                                     real bed_volume) {
  const std::vector<index_t> body = body_of_sphere(system);
  const std::size_t nb = system.n_bodies();
  if (body_class.size() != nb)
    throw InputError(cat("contact statistics: ", body_class.size(), " class labels for ", nb,
                         " bodies"));
  if (n_classes < 1) throw InputError("contact statistics: need at least one class");
  for (std::size_t b = 0; b < nb; ++b)
    if (body_class[b] < 0 || body_class[b] >= n_classes)
      throw InputError(cat("contact statistics: body ", b, " has class ", body_class[b],
                           ", expected 0..", n_classes - 1));
  ContactStatistics st;
  st.bodies = nb;
  st.coordination.assign(nb, 0);
  st.body_wall_contacts.assign(nb, 0);
  std::vector<std::uint64_t> pairs, walls;
  real radius_sum = 0;
  for (const auto& c : contacts) {
    const std::uint64_t bi = body[c.sphere_i];
    if (c.sphere_j >= 0) {
      const std::uint64_t bj = body[std::size_t(c.sphere_j)];
      if (bi == bj) continue;
      ++st.sphere_contacts;
      radius_sum += c.contact_radius;
      pairs.push_back(std::min(bi, bj) << 32 | std::max(bi, bj));
    } else {
      walls.push_back(bi << 32 | std::uint64_t(-1 - c.sphere_j));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::sort(walls.begin(), walls.end());
  walls.erase(std::unique(walls.begin(), walls.end()), walls.end());
  st.body_contacts = pairs.size();
  st.wall_contacts = walls.size();
  const std::size_t nc = std::size_t(n_classes);
  st.pair_contacts.assign(nc, std::vector<std::size_t>(nc, 0));
  st.per_particle.assign(nc, std::vector<real>(nc, 0));
  st.class_count.assign(nc, 0);
  for (std::size_t b = 0; b < nb; ++b) ++st.class_count[std::size_t(body_class[b])];
  std::vector<std::vector<std::size_t>> ends(nc, std::vector<std::size_t>(nc, 0));
  for (const std::uint64_t p : pairs) {
    const std::size_t a = std::size_t(p >> 32), b = std::size_t(p & 0xffffffffu);
    ++st.coordination[a];
    ++st.coordination[b];
    const std::size_t ca = std::size_t(body_class[a]), cb = std::size_t(body_class[b]);
    ++st.pair_contacts[std::min(ca, cb)][std::max(ca, cb)];
    ++ends[ca][cb];  // a class-ca body with a class-cb neighbour
    ++ends[cb][ca];
  }
  for (const std::uint64_t w : walls) ++st.body_wall_contacts[std::size_t(w >> 32)];
  for (std::size_t a = 0; a < nc; ++a)
    for (std::size_t b = 0; b < nc; ++b)
      st.per_particle[a][b] = st.class_count[a] ? real(ends[a][b]) / real(st.class_count[a]) : 0;
  if (nb > 0) {
    st.mean_coordination = 2.0 * real(st.body_contacts) / real(nb);
    st.mean_coordination_with_walls = (2.0 * real(st.body_contacts) + real(st.wall_contacts)) / real(nb);
    std::size_t rattlers = 0;
    for (std::size_t b = 0; b < nb; ++b)
      if (st.coordination[b] + st.body_wall_contacts[b] < 2) ++rattlers;
    st.rattler_fraction = real(rattlers) / real(nb);
  }
  if (st.sphere_contacts) st.mean_contact_radius = radius_sum / real(st.sphere_contacts);
  if (bed_volume > 0) st.contact_density = real(st.body_contacts) / bed_volume;
  return st;
}

BedReport analyse_bed(const Simulation& sim, const BedRegion& region,
                      const std::vector<int>& body_class,
                      const std::vector<std::string>& class_names,
                      const BedAnalysisSettings& settings) {
  const ParticleSystem& system = sim.system();
  BedReport r;
  r.region = region;
  r.class_names = class_names;
  real cell = settings.height_cell_size;
  const auto info = bodies(system);
  if (cell <= 0) {
    real sum = 0;
    for (const auto& b : info) sum += std::cbrt(6 * b.volume / pi);
    cell = info.empty() ? 1e-3 : sum / real(info.size());
  }
  r.height = measure_bed_height(system, region, cell);
  r.top_plane = settings.top_plane;
  r.bed_height = top_plane_height(r.height, r.top_plane);
  r.mass = bed_mass(system, region);
  if (r.bed_height > 0) r.bulk_density = r.mass / (region.area() * r.bed_height);
  if (r.height.max_height > 0) r.bulk_density_max = r.mass / (region.area() * r.height.max_height);
  r.layers = layer_solid_fraction(system, region, settings.layer_thickness, settings.n_layers,
                                  settings.layer_columns);
  const auto contacts = sim.contacts();
  r.contacts = contact_statistics(system, contacts, body_class, int(class_names.size()),
                                  region.area() * r.bed_height);
  // Contacts per layer (body contacts, located at the mean point of their sphere contacts).
  const std::vector<index_t> body = body_of_sphere(system);
  std::vector<std::pair<std::uint64_t, Vec3>> points;
  for (const auto& c : contacts) {
    if (c.sphere_j < 0) continue;
    const std::uint64_t bi = body[c.sphere_i], bj = body[std::size_t(c.sphere_j)];
    if (bi == bj) continue;
    points.push_back({std::min(bi, bj) << 32 | std::max(bi, bj), c.point});
  }
  std::sort(points.begin(), points.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::size_t> per_layer(r.layers.size(), 0);
  for (std::size_t k = 0; k < points.size();) {
    std::size_t m = k;
    Vec3 mean = Vec3::Zero();
    while (m < points.size() && points[m].first == points[k].first) mean += points[m++].second;
    mean /= real(m - k);
    const real z = mean.z() - region.floor_z;
    const int layer = int(std::floor(z / settings.layer_thickness));
    if (layer >= 0 && layer < int(r.layers.size())) ++per_layer[std::size_t(layer)];
    k = m;
  }
  for (std::size_t k = 0; k < r.layers.size(); ++k)
    r.layers[k].contact_density =
        real(per_layer[k]) / (region.area() * settings.layer_thickness);
  return r;
}

std::vector<std::string> write_bed_report(const BedReport& r, const Simulation& sim,
                                          const std::vector<int>& body_class,
                                          const std::filesystem::path& directory,
                                          const std::string& prefix) {
  const auto& st = r.contacts;
  std::vector<std::string> files;
  {
    io::CsvTable t({"mass_g", "area_mm2", "bed_height_mm", "max_height_mm", "cells",
                    "bulk_density_g_cm3", "bulk_density_max_height_g_cm3", "bodies",
                    "sphere_contacts", "body_contacts", "wall_contacts", "mean_coordination",
                    "mean_coordination_with_walls", "rattler_fraction", "mean_contact_radius_mm",
                    "contact_density_per_mm3", "mean_top_height_mm", "min_cell_height_mm"});
    t.add_row({r.mass * 1e3, r.region.area() * 1e6, r.bed_height * 1e3,
               r.height.max_height * 1e3, real(r.height.cells), r.bulk_density * 1e-3,
               r.bulk_density_max * 1e-3, real(st.bodies), real(st.sphere_contacts),
               real(st.body_contacts), real(st.wall_contacts), st.mean_coordination,
               st.mean_coordination_with_walls, st.rattler_fraction,
               st.mean_contact_radius * 1e3, st.contact_density * 1e-9,
               r.height.mean_top_height * 1e3, r.height.min_cell_height * 1e3});
    t.write(directory / (prefix + "_summary.csv"),
            {"bed analysis: bed height = top plane '" + r.top_plane.describe() +
             "' of the top-surface height map (see docs/validation/packing.md)"});
    files.push_back(prefix + "_summary.csv");
  }
  {
    io::CsvTable t({"layer", "z_bottom_mm", "z_top_mm", "solid_volume_mm3", "solid_fraction",
                    "porosity", "contact_density_per_mm3"});
    for (std::size_t k = 0; k < r.layers.size(); ++k) {
      const auto& l = r.layers[k];
      t.add_row({real(k), l.z_bottom * 1e3, l.z_top * 1e3, l.solid_volume * 1e9, l.solid_fraction,
                 1 - l.solid_fraction, l.contact_density * 1e-9});
    }
    t.write(directory / (prefix + "_layers.csv"),
            {"solid fraction per horizontal layer above the floor (exact sphere-slab volumes, "
             "clump overlaps counted once)"});
    files.push_back(prefix + "_layers.csv");
  }
  {
    io::CsvTable t({"class_a", "class_b", "bodies_a", "bodies_b", "body_contacts",
                    "contacts_per_a_particle", "contacts_per_b_particle"});
    const std::size_t n = r.class_names.size();
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a; b < n; ++b)
        t.add_row({r.class_names[a], r.class_names[b]},
                  {real(st.class_count[a]), real(st.class_count[b]), real(st.pair_contacts[a][b]),
                   st.per_particle[a][b], st.per_particle[b][a]});
    t.write(directory / (prefix + "_contact_classes.csv"),
            {"body contacts by class pair; contacts_per_a_particle = mean number of class-b "
             "neighbours of a class-a body"});
    files.push_back(prefix + "_contact_classes.csv");
  }
  {
    const ParticleSystem& ps = sim.system();
    const SphereArrays& s = ps.spheres;
    const auto body = body_of_sphere(ps);
    io::VtuWriter vtu(s.position);
    std::vector<int> body_id(s.size()), cls(s.size()), z(s.size()), zw(s.size()), layer(s.size());
    std::vector<double> phi(s.size(), 0);
    const real t = r.layers.empty() ? 1 : r.layers[0].z_top - r.layers[0].z_bottom;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::size_t b = body[i];
      body_id[i] = int(b);
      cls[i] = body_class[b];
      z[i] = st.coordination.empty() ? 0 : st.coordination[b];
      zw[i] = st.body_wall_contacts.empty() ? 0 : st.body_wall_contacts[b];
      const int k = int(std::floor((s.position[i].z() - r.region.floor_z) / t));
      layer[i] = k >= 0 && k < int(r.layers.size()) ? k : -1;
      if (layer[i] >= 0) phi[i] = r.layers[std::size_t(k)].solid_fraction;
    }
    vtu.add_point_scalar("radius", s.radius);
    vtu.add_point_integer("body_id", body_id);
    vtu.add_point_integer("class", cls);
    vtu.add_point_integer("body_coordination", z);
    vtu.add_point_integer("wall_contacts", zw);
    vtu.add_point_integer("layer", layer);
    vtu.add_point_scalar("layer_solid_fraction", phi);
    vtu.write(directory / (prefix + ".vtu"));
    files.push_back(prefix + ".vtu");
  }
  return files;
}

}  // namespace dem::analysis
