#include "dem/io/checkpoint.h"

#include "dem/core/error.h"
#include "dem/core/version.h"
#include "dem/io/hdf5_file.h"

namespace dem::io {

namespace {
std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}
std::vector<Vec3> unflatten(const std::vector<double>& d) {
  std::vector<Vec3> out(d.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return out;
}
template <class T, class U>
std::vector<T> convert(const std::vector<U>& v) {
  return std::vector<T>(v.begin(), v.end());
}
constexpr std::int64_t format_version = 1;
}  // namespace

void save_checkpoint(const Simulation& sim, const std::filesystem::path& path, const CheckpointExtras& extras) {
  for (const auto& [name, values] : extras)
    for (const char* own : {"spheres", "clumps", "walls", "neighbors", "contacts"})
      if (name == own || name.rfind(std::string(own) + "/", 0) == 0)
        throw InputError(cat("save_checkpoint: extra dataset '", name, "' is in the checkpoint's own group '", own, "'"));
  Hdf5Writer h5(path);
  const ParticleSystem& ps = sim.system();
  const SphereArrays& s = ps.spheres;
  h5.attribute("format", std::string("anode-dem checkpoint"));
  h5.attribute("format_version", format_version);
  h5.attribute("project_version", std::string(project_version));
  h5.attribute("git_revision", std::string(git_revision));
  h5.attribute("time", sim.time());
  h5.attribute("step", std::int64_t(sim.step_count()));
  h5.attribute("time_step", sim.settings().time_step);
  h5.attribute("density_scale", ps.density_scale());

  h5.write("spheres/position", flatten(s.position), 3);
  h5.write("spheres/velocity", flatten(s.velocity), 3);
  h5.write("spheres/angular_velocity", flatten(s.angular_velocity), 3);
  h5.write("spheres/force", flatten(s.force), 3);
  h5.write("spheres/torque", flatten(s.torque), 3);
  h5.write("spheres/radius", s.radius);
  h5.write("spheres/body_mass", s.body_mass);
  h5.write("spheres/inverse_inertia", s.inverse_inertia);
  h5.write("spheres/material", convert<std::uint32_t>(s.material));
  h5.write("spheres/clump", convert<std::int64_t>(s.clump));
  h5.write("spheres/body_offset", flatten(s.body_offset), 3);

  const ClumpArrays& c = ps.clumps;
  std::vector<double> q;
  for (const auto& o : c.orientation) q.insert(q.end(), {o.w(), o.x(), o.y(), o.z()});
  h5.write("clumps/position", flatten(c.position), 3);
  h5.write("clumps/velocity", flatten(c.velocity), 3);
  h5.write("clumps/force", flatten(c.force), 3);
  h5.write("clumps/torque", flatten(c.torque), 3);
  h5.write("clumps/angular_momentum", flatten(c.angular_momentum), 3);
  h5.write("clumps/orientation_wxyz", q, 4);
  h5.write("clumps/principal_inertia", flatten(c.principal_inertia), 3);
  h5.write("clumps/mass", c.mass);
  h5.write("clumps/first_member", c.first_member);
  h5.write("clumps/n_members", c.n_members);
  h5.write("clumps/shape", c.shape);

  std::vector<Vec3> wd, wv, wf, wt;
  std::vector<double> wa;
  for (const auto& w : sim.walls()) {
    wd.push_back(w.displacement());
    wv.push_back(w.velocity());
    wf.push_back(w.force);
    wt.push_back(w.torque);
    wa.push_back(w.angle());
  }
  h5.write("walls/displacement", flatten(wd), 3);
  h5.write("walls/velocity", flatten(wv), 3);
  h5.write("walls/force", flatten(wf), 3);
  h5.write("walls/torque", flatten(wt), 3);
  h5.write("walls/angle", wa);

  const NeighborList::State nl = sim.neighbors().state();
  h5.attribute("history_size", std::int64_t(sim.neighbors().history_size()));
  h5.attribute("skin", sim.neighbors().skin());
  h5.write("neighbors/first", nl.first);
  h5.write("neighbors/second", nl.second);
  h5.write("neighbors/history", nl.history);
  h5.write("neighbors/reference_positions", flatten(nl.reference_positions), 3);
  h5.write("neighbors/reference_wall_displacements", flatten(nl.reference_wall_displacements), 3);
  h5.write("neighbors/reference_wall_angles", nl.reference_wall_angles);
  for (std::size_t w = 0; w < nl.wall_spheres.size(); ++w) {
    h5.write("neighbors/wall" + std::to_string(w) + "/spheres", nl.wall_spheres[w]);
    h5.write("neighbors/wall" + std::to_string(w) + "/history", nl.wall_history[w]);
  }

  // Snapshot of the contact network for the coupling layer.
  const auto contacts = sim.contacts();
  std::vector<std::int64_t> pair;
  std::vector<Vec3> point, normal, tangential;
  std::vector<double> overlap, radius, fn;
  for (const auto& k : contacts) {
    pair.insert(pair.end(), {std::int64_t(k.sphere_i), k.sphere_j});
    point.push_back(k.point);
    normal.push_back(k.normal);
    tangential.push_back(k.tangential_force);
    overlap.push_back(k.overlap);
    radius.push_back(k.contact_radius);
    fn.push_back(k.normal_force);
  }
  h5.write("contacts/pair", pair, 2);
  h5.write("contacts/point", flatten(point), 3);
  h5.write("contacts/normal", flatten(normal), 3);
  h5.write("contacts/overlap", overlap);
  h5.write("contacts/geometric_contact_radius", radius);
  h5.write("contacts/normal_force", fn);
  h5.write("contacts/tangential_force", flatten(tangential), 3);
  for (const auto& [name, values] : extras) h5.write(name, values);
  h5.commit();
}

void load_checkpoint(Simulation& sim, const std::filesystem::path& path) {
  Hdf5Reader h5(path);
  if (h5.attribute_string("format") != "anode-dem checkpoint")
    throw InputError(cat(path, " is not an anode-dem checkpoint"));
  if (h5.attribute_int64("format_version") != format_version)
    throw InputError(cat(path, ": checkpoint format version ", h5.attribute_int64("format_version"),
                         " is not supported (expected ", format_version, ")"));
  ParticleSystem& ps = sim.system();
  if (h5.attribute_double("density_scale") != ps.density_scale())
    throw InputError(cat(path, ": density_scale differs from the current input"));
  SphereArrays& s = ps.spheres;
  s.position = unflatten(h5.read_double("spheres/position"));
  s.velocity = unflatten(h5.read_double("spheres/velocity"));
  s.angular_velocity = unflatten(h5.read_double("spheres/angular_velocity"));
  s.force = unflatten(h5.read_double("spheres/force"));
  s.torque = unflatten(h5.read_double("spheres/torque"));
  s.radius = h5.read_double("spheres/radius");
  s.body_mass = h5.read_double("spheres/body_mass");
  s.inverse_inertia = h5.read_double("spheres/inverse_inertia");
  s.material = convert<std::uint16_t>(h5.read_uint32("spheres/material"));
  s.clump = convert<std::int32_t>(h5.read_int64("spheres/clump"));
  s.body_offset = unflatten(h5.read_double("spheres/body_offset"));
  for (const auto m : s.material)
    if (m >= ps.materials().size())
      throw InputError(cat(path, ": sphere material ", m, " is not defined in the current input"));

  ClumpArrays& c = ps.clumps;
  c.position = unflatten(h5.read_double("clumps/position"));
  c.velocity = unflatten(h5.read_double("clumps/velocity"));
  c.force = unflatten(h5.read_double("clumps/force"));
  c.torque = unflatten(h5.read_double("clumps/torque"));
  c.angular_momentum = unflatten(h5.read_double("clumps/angular_momentum"));
  const auto q = h5.read_double("clumps/orientation_wxyz");
  c.orientation.resize(q.size() / 4);
  for (std::size_t k = 0; k < c.orientation.size(); ++k)
    c.orientation[k] = Quat(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]);
  c.principal_inertia = unflatten(h5.read_double("clumps/principal_inertia"));
  c.mass = h5.read_double("clumps/mass");
  c.first_member = h5.read_uint32("clumps/first_member");
  c.n_members = h5.read_uint32("clumps/n_members");
  c.shape = h5.read_uint32("clumps/shape");

  auto& walls = sim.walls();
  const auto wd = unflatten(h5.read_double("walls/displacement"));
  const auto wv = unflatten(h5.read_double("walls/velocity"));
  const auto wf = unflatten(h5.read_double("walls/force"));
  const auto wt = unflatten(h5.read_double("walls/torque"));
  const auto wa = h5.read_double("walls/angle");
  if (wd.size() != walls.size())
    throw InputError(cat(path, ": checkpoint has ", wd.size(), " walls, the input defines ",
                         walls.size()));
  const real time = h5.attribute_double("time");
  for (std::size_t w = 0; w < walls.size(); ++w) {
    walls[w].set_state(wd[w], wa[w], wv[w], time);
    walls[w].force = wf[w];
    walls[w].torque = wt[w];
  }

  if (std::size_t(h5.attribute_int64("history_size")) != sim.settings().contact.history_size(sim.system().materials()))
    throw InputError(cat(path, ": contact history size differs (another contact law?)"));
  NeighborList::State nl;
  nl.first = h5.read_uint32("neighbors/first");
  nl.second = h5.read_uint32("neighbors/second");
  nl.history = h5.read_double("neighbors/history");
  nl.reference_positions = unflatten(h5.read_double("neighbors/reference_positions"));
  nl.reference_wall_displacements =
      unflatten(h5.read_double("neighbors/reference_wall_displacements"));
  nl.reference_wall_angles = h5.read_double("neighbors/reference_wall_angles");
  for (std::size_t w = 0; w < walls.size(); ++w) {
    nl.wall_spheres.push_back(h5.read_uint32("neighbors/wall" + std::to_string(w) + "/spheres"));
    nl.wall_history.push_back(h5.read_double("neighbors/wall" + std::to_string(w) + "/history"));
  }
  sim.setup_from_restart(h5.attribute_double("skin"), std::move(nl));
  sim.set_clock(time, std::uint64_t(h5.attribute_int64("step")));
}

}  // namespace dem::io
