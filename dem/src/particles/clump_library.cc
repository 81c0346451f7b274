#include "dem/particles/clump_library.h"

#include <cmath>

#include "dem/core/error.h"
#include "dem/io/csv_reader.h"
#include "dem/io/csv_writer.h"

namespace dem {

real sphere_union_area(const std::vector<MemberSphere>& spheres, int points_per_sphere) {
  if (points_per_sphere < 1)
    throw InputError(cat("points per sphere = ", points_per_sphere, " must be >= 1"));
  const real golden_angle = pi * (3 - std::sqrt(5.0));
  const int n = points_per_sphere;
  real area = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto& s = spheres[i];
    // Neighbours that can hide part of sphere i.
    std::vector<std::size_t> near;
    for (std::size_t j = 0; j < spheres.size(); ++j)
      if (j != i && (spheres[j].centre - s.centre).norm() < s.radius + spheres[j].radius)
        near.push_back(j);
    int exposed = 0;
    for (int k = 0; k < n; ++k) {
      const real z = 1 - (2 * k + 1) / real(n), r = std::sqrt(std::max<real>(0, 1 - z * z));
      const real a = golden_angle * k;
      const Vec3 p = s.centre + s.radius * Vec3(r * std::cos(a), r * std::sin(a), z);
      bool hidden = false;
      for (std::size_t j : near) {
        const auto& o = spheres[j];
        // Identical spheres: the one with the lower index keeps the surface.
        if ((p - o.centre).squaredNorm() < o.radius * o.radius ||
            (j < i && o.radius == s.radius && o.centre == s.centre)) {
          hidden = true;
          break;
        }
      }
      exposed += !hidden;
    }
    area += 4 * pi * s.radius * s.radius * exposed / real(n);
  }
  return area;
}

real clump_sphericity(const ClumpTemplate& shape, int points_per_sphere) {
  const real area = sphere_union_area(shape.members, points_per_sphere);
  return std::cbrt(pi) * std::pow(6 * shape.volume, two_thirds) / area;
}

ClumpTemplate scaled(const ClumpTemplate& shape, real factor) {
  if (!(factor > 0)) throw InputError(cat("clump scale factor = ", factor, " must be > 0"));
  ClumpTemplate t = shape;
  for (auto& m : t.members) {
    m.centre *= factor;
    m.radius *= factor;
  }
  t.volume *= factor * factor * factor;
  t.principal_inertia *= std::pow(factor, 5);
  t.bounding_radius *= factor;
  return t;
}

ClumpTemplate scaled_to_volume(const ClumpTemplate& shape, real volume) {
  if (!(shape.volume > 0)) throw InputError("clump template has no volume");
  if (!(volume > 0)) throw InputError(cat("target volume = ", volume, " m^3 must be > 0"));
  return scaled(shape, std::cbrt(volume / shape.volume));
}

std::vector<ClumpTemplate> ClumpLibrary::templates() const {
  std::vector<ClumpTemplate> t;
  for (const auto& s : shapes) t.push_back(s.shape);
  return t;
}

std::vector<real> ClumpLibrary::sphericities(bool of_mesh) const {
  std::vector<real> psi;
  for (const auto& s : shapes) psi.push_back(of_mesh ? s.mesh_sphericity : s.clump_sphericity);
  return psi;
}

void write_clump_library(const ClumpLibrary& library, const std::filesystem::path& directory) {
  io::CsvTable members({"shape", "name", "sphere", "x_m", "y_m", "z_m", "radius_m"});
  io::CsvTable shapes({"shape", "name", "n_spheres", "clump_volume_m3", "inertia_1_m5",
                       "inertia_2_m5", "inertia_3_m5", "volume_quadrature_error",
                       "mesh_volume_m3", "volume_error", "mesh_sphericity", "clump_sphericity",
                       "bounding_radius_m"});
  for (std::size_t k = 0; k < library.shapes.size(); ++k) {
    const auto& s = library.shapes[k];
    for (std::size_t i = 0; i < s.shape.members.size(); ++i) {
      const auto& m = s.shape.members[i];
      members.add_row({std::to_string(k), s.name, std::to_string(i)},
                      {m.centre.x(), m.centre.y(), m.centre.z(), m.radius});
    }
    shapes.add_row({std::to_string(k), s.name, std::to_string(s.shape.members.size())},
                   {s.shape.volume, s.shape.principal_inertia.x(), s.shape.principal_inertia.y(),
                    s.shape.principal_inertia.z(), s.shape.volume_error, s.mesh_volume,
                    s.volume_error(), s.mesh_sphericity, s.clump_sphericity,
                    s.shape.bounding_radius});
  }
  members.write(directory / "clumps.csv",
                {"clump library: member spheres in each shape's principal frame [m]"});
  shapes.write(directory / "shapes.csv",
               {"clump library: mass properties per unit density and fit report per shape",
                "volume_error = V_clump / V_mesh - 1; sphericity = pi^(1/3) (6V)^(2/3) / A"});
}

ClumpLibrary read_clump_library(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const fs::path clumps = fs::is_directory(path) ? path / "clumps.csv" : path;
  const fs::path summary = clumps.parent_path() / "shapes.csv";
  const io::CsvFile csv(clumps);
  const auto c_shape = csv.column("shape"), c_name = csv.column("name"),
             c_sphere = csv.column("sphere"), c_x = csv.column("x_m"), c_y = csv.column("y_m"),
             c_z = csv.column("z_m"), c_r = csv.column("radius_m");
  ClumpLibrary lib;
  for (std::size_t row = 0; row < csv.n_rows(); ++row) {
    const double k = csv.number(row, c_shape), i = csv.number(row, c_sphere);
    if (k != std::floor(k) || k < 0 || std::size_t(k) > lib.shapes.size())
      throw InputError(csv.where(row, c_shape) +
                       cat("shape index ", k, " out of order (shapes are numbered 0, 1, ... ",
                           "in order; the next new one is ", lib.shapes.size(), ")"));
    if (std::size_t(k) == lib.shapes.size()) {
      lib.shapes.emplace_back();
      lib.shapes.back().name = csv.text(row, c_name);
    }
    auto& rec = lib.shapes.back();
    if (i != double(rec.shape.members.size()))
      throw InputError(csv.where(row, c_sphere) +
                       cat("sphere index ", i, ", expected ", rec.shape.members.size()));
    const real r = csv.number(row, c_r);
    if (!(r > 0)) throw InputError(csv.where(row, c_r) + "radius must be > 0");
    rec.shape.members.push_back({Vec3(csv.number(row, c_x), csv.number(row, c_y), csv.number(row, c_z)), r});
  }
  if (lib.shapes.empty()) throw InputError(cat(clumps.string(), ": no clumps"));
  if (fs::exists(summary)) {
    const io::CsvFile s(summary);
    if (s.n_rows() != lib.shapes.size())
      throw InputError(cat(summary.string(), ": ", s.n_rows(), " shapes, but ", clumps.string(),
                           " has ", lib.shapes.size()));
    const auto c_v = s.column("clump_volume_m3"), c_i1 = s.column("inertia_1_m5"),
               c_i2 = s.column("inertia_2_m5"), c_i3 = s.column("inertia_3_m5"),
               c_q = s.column("volume_quadrature_error"), c_mv = s.column("mesh_volume_m3"),
               c_mpsi = s.column("mesh_sphericity"), c_cpsi = s.column("clump_sphericity"),
               c_n = s.column("n_spheres");
    for (std::size_t row = 0; row < s.n_rows(); ++row) {
      auto& rec = lib.shapes[row];
      if (s.number(row, c_n) != double(rec.shape.members.size()))
        throw InputError(s.where(row, c_n) + cat("expected ", rec.shape.members.size(),
                                                 " spheres as in ", clumps.string()));
      rec.shape.volume = s.number(row, c_v);
      if (!(rec.shape.volume > 0)) throw InputError(s.where(row, c_v) + "volume must be > 0");
      rec.shape.principal_inertia = Vec3(s.number(row, c_i1), s.number(row, c_i2), s.number(row, c_i3));
      rec.shape.volume_error = s.number(row, c_q);
      rec.mesh_volume = s.number_or(row, c_mv, 0);
      rec.mesh_sphericity = s.number_or(row, c_mpsi, 0);
      rec.clump_sphericity = s.number(row, c_cpsi);
      rec.shape.bounding_radius = 0;
      for (const auto& m : rec.shape.members)
        rec.shape.bounding_radius = std::max(rec.shape.bounding_radius, m.centre.norm() + m.radius);
    }
  } else {
    for (auto& rec : lib.shapes) {
      rec.shape = ClumpTemplate::from_spheres(rec.shape.members);
      rec.clump_sphericity = clump_sphericity(rec.shape);
    }
  }
  return lib;
}

}  // namespace dem
