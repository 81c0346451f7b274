#include "dem/io/particle_output.h"

#include "dem/io/vtk_writer.h"

namespace dem::io {

void write_spheres_vtu(const Simulation& sim, const std::filesystem::path& path) {
  const ParticleSystem& ps = sim.system();
  const SphereArrays& s = ps.spheres;
  VtuWriter vtu(s.position);
  std::vector<int> body(s.size()), clump(s.size()), material(s.size());
  std::vector<Vec3> force(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    clump[i] = s.clump[i];
    body[i] = s.clump[i] >= 0 ? s.clump[i] : int(ps.n_clumps() + i);
    material[i] = s.material[i];
  }
  vtu.add_point_scalar("radius", s.radius);
  vtu.add_point_integer("body_id", body);
  vtu.add_point_integer("clump", clump);
  vtu.add_point_integer("material", material);
  vtu.add_point_vector("velocity", s.velocity);
  vtu.add_point_vector("angular_velocity", s.angular_velocity);
  vtu.add_point_integer("coordination", sim.coordination());
  vtu.add_point_vector("force", s.force);
  vtu.write(path);
}

void write_clumps_vtu(const Simulation& sim, const std::filesystem::path& path) {
  const ParticleSystem& ps = sim.system();
  const ClumpArrays& c = ps.clumps;
  VtuWriter vtu(c.position);
  std::vector<Vec3> omega(c.size()), a1(c.size()), a2(c.size()), a3(c.size());
  std::vector<int> shape(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    omega[k] = ps.clump_angular_velocity(k);
    const Mat3 r = c.orientation[k].toRotationMatrix();
    a1[k] = r.col(0);
    a2[k] = r.col(1);
    a3[k] = r.col(2);
    shape[k] = int(c.shape[k]);
  }
  vtu.add_point_scalar("mass", c.mass);
  vtu.add_point_vector("principal_inertia", c.principal_inertia);
  vtu.add_point_integer("shape", shape);
  vtu.add_point_vector("velocity", c.velocity);
  vtu.add_point_vector("angular_velocity", omega);
  vtu.add_point_vector("principal_axis_1", a1);
  vtu.add_point_vector("principal_axis_2", a2);
  vtu.add_point_vector("principal_axis_3", a3);
  vtu.write(path);
}

void write_contacts_vtu(const Simulation& sim, const std::filesystem::path& path) {
  const SphereArrays& s = sim.system().spheres;
  const auto contacts = sim.contacts();
  std::vector<Vec3> points = s.position;
  std::vector<std::pair<index_t, index_t>> lines;
  std::vector<double> fn, overlap, radius;
  std::vector<Vec3> ft;
  for (const auto& c : contacts) {
    index_t other;
    if (c.sphere_j >= 0) {
      other = index_t(c.sphere_j);
    } else {
      points.push_back(c.point);
      other = index_t(points.size() - 1);
    }
    lines.emplace_back(c.sphere_i, other);
    fn.push_back(c.normal_force);
    overlap.push_back(c.overlap);
    radius.push_back(c.contact_radius);
    ft.push_back(c.tangential_force);
  }
  if (lines.empty()) {  // keep the file valid and readable: a single degenerate line
    if (points.empty()) points.push_back(Vec3::Zero());
    lines.emplace_back(0, 0);
    fn.push_back(0);
    overlap.push_back(0);
    radius.push_back(0);
    ft.push_back(Vec3::Zero());
  }
  VtuWriter vtu(points, lines);
  vtu.add_cell_scalar("normal_force", fn);
  vtu.add_cell_vector("tangential_force", ft);
  vtu.add_cell_scalar("overlap", overlap);
  vtu.add_cell_scalar("contact_radius", radius);
  vtu.write(path);
}

}  // namespace dem::io
