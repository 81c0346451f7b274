// DEM throughput benchmark of anode-dem, matched to the peer decks of shared/bench-peers
// (bench/peers/bench.lig, bench/peers/bench_clump.lig): spheres d = 2 mm, 1500 kg/m^3, gravity,
// closed box of 6 frictional planes, linear spring-dashpot (kn = 1e4 N/m, e = 0.5), tangential
// spring kt = 2/7 kn with dashpot c_n/2, Coulomb mu = 0.27.
//
// Reads a LAMMPS data file (Atoms # sphere: id type diameter density x y z [ix iy iz], optional
// Molecules section: id mol) or a LAMMPS dump (ITEM: ATOMS id [mol] x y z ...). With a Molecules
// column and --template FILE (gen_clumps.py's .template: x y z r per member), each molecule
// becomes one rigid clump of that template (ClumpTemplate::from_spheres); its pose is the
// least-squares (Kabsch) fit of the template to the member positions.
//
// Optionally settles (--settle-steps at --settle-dt, --write-dump), then times --steps steps of
// Simulation::step() with no output inside the loop, and prints one `key = value` per line.
//
// usage: dem_throughput (--data FILE | --dump FILE) [--template FILE] [--steps N] [--dt 2e-6]
//          [--skin 2e-4] [--settle-steps N] [--settle-dt 5e-6] [--write-dump FILE]
//          [--clump-mass KG] [--diameter 2e-3] [--density 1500] [--zhi Z]
// Threads: OMP_NUM_THREADS.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SVD>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem/core/error.h"
#include "dem/integrate/simulation.h"
#include "dem/particles/clump_template.h"
#include "dem/particles/material.h"
#include "dem/particles/particle_system.h"
#include "dem/scenes/container.h"

namespace {

using dem::real;
using dem::Vec3;

struct Atom {
  long id = 0;
  long mol = 0;
  real diameter = 0, density = 0;
  Vec3 x = Vec3::Zero();
};

struct Bed {
  std::vector<Atom> atoms;  // sorted by id
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  bool has_mol = false;
};

[[noreturn]] void fail(const std::string& m) { throw std::runtime_error(m); }

std::string strip_comment(const std::string& l) {
  const auto p = l.find('#');
  return p == std::string::npos ? l : l.substr(0, p);
}

bool blank(const std::string& l) { return l.find_first_not_of(" \t\r\n") == std::string::npos; }

// LAMMPS data file, atom_style sphere.
Bed read_data(const std::string& path, real default_d, real default_rho) {
  std::ifstream in(path);
  if (!in) fail("cannot open data file " + path);
  Bed bed;
  std::string line;
  long n_atoms = -1;
  std::map<long, long> mol;
  std::getline(in, line);  // title
  std::string section;
  while (std::getline(in, line)) {
    const std::string l = strip_comment(line);
    if (blank(l)) continue;
    std::istringstream ss(l);
    const bool title = std::isalpha(static_cast<unsigned char>(l[l.find_first_not_of(" \t")]));
    if (title) {  // section title: Atoms, Velocities, Molecules, ...
      std::istringstream t(l);
      t >> section;
      continue;
    }
    if (section.empty()) {  // header
      real a, b;
      if (l.find(" atoms") != std::string::npos) ss >> n_atoms;
      else if (l.find("xlo") != std::string::npos) { ss >> a >> b; bed.lo.x() = a; bed.hi.x() = b; }
      else if (l.find("ylo") != std::string::npos) { ss >> a >> b; bed.lo.y() = a; bed.hi.y() = b; }
      else if (l.find("zlo") != std::string::npos) { ss >> a >> b; bed.lo.z() = a; bed.hi.z() = b; }
      continue;
    }
    if (section == "Atoms") {
      Atom a;
      int type;
      ss >> a.id >> type >> a.diameter >> a.density >> a.x.x() >> a.x.y() >> a.x.z();
      if (!ss) fail("bad Atoms line in " + path + ": " + line);
      if (!(a.diameter > 0)) a.diameter = default_d;
      if (!(a.density > 0)) a.density = default_rho;
      bed.atoms.push_back(a);
    } else if (section == "Molecules") {
      long id, m;
      ss >> id >> m;
      mol[id] = m;
    }
  }
  if (n_atoms >= 0 && long(bed.atoms.size()) != n_atoms)
    fail(dem::cat(path, ": header says ", n_atoms, " atoms, read ", bed.atoms.size()));
  if (!mol.empty()) {
    bed.has_mol = true;
    for (auto& a : bed.atoms) a.mol = mol.at(a.id);
  }
  std::sort(bed.atoms.begin(), bed.atoms.end(), [](const Atom& a, const Atom& b) { return a.id < b.id; });
  return bed;
}

// LAMMPS dump (text, one snapshot; the last one wins if several).
Bed read_dump(const std::string& path, real default_d, real default_rho) {
  std::ifstream in(path);
  if (!in) fail("cannot open dump file " + path);
  Bed bed;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      std::getline(in, line);
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      for (int d = 0; d < 3; ++d) {
        std::getline(in, line);
        std::istringstream ss(line);
        ss >> bed.lo[d] >> bed.hi[d];
      }
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream h(line.substr(11));
      std::vector<std::string> cols;
      for (std::string c; h >> c;) cols.push_back(c);
      auto col = [&](const std::string& n) {
        const auto it = std::find(cols.begin(), cols.end(), n);
        return it == cols.end() ? -1 : int(it - cols.begin());
      };
      const int ci = col("id"), cm = col("mol"), cx = col("x"), cy = col("y"), cz = col("z"),
                cr = col("radius");
      if (ci < 0 || cx < 0 || cy < 0 || cz < 0) fail("dump " + path + " needs id x y z columns");
      bed.atoms.clear();
      bed.has_mol = cm >= 0;
      std::vector<real> v(cols.size());
      while (in.peek() != 'I' && std::getline(in, line)) {
        if (blank(line)) continue;
        std::istringstream ss(line);
        for (auto& x : v) ss >> x;
        Atom a;
        a.id = long(v[std::size_t(ci)]);
        a.mol = cm >= 0 ? long(v[std::size_t(cm)]) : 0;
        a.x = Vec3(v[std::size_t(cx)], v[std::size_t(cy)], v[std::size_t(cz)]);
        a.diameter = cr >= 0 ? 2 * v[std::size_t(cr)] : default_d;
        a.density = default_rho;
        bed.atoms.push_back(a);
      }
    }
  }
  if (bed.atoms.empty()) fail("no atoms in dump " + path);
  std::sort(bed.atoms.begin(), bed.atoms.end(), [](const Atom& a, const Atom& b) { return a.id < b.id; });
  return bed;
}

std::vector<dem::MemberSphere> read_template(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail("cannot open template " + path);
  std::vector<dem::MemberSphere> m;
  for (std::string line; std::getline(in, line);) {
    if (blank(strip_comment(line))) continue;
    std::istringstream ss(line);
    dem::MemberSphere s;
    ss >> s.centre.x() >> s.centre.y() >> s.centre.z() >> s.radius;
    if (!ss) fail("bad template line: " + line);
    m.push_back(s);
  }
  return m;
}

// Rotation R and translation t minimising sum |t + R b_k - a_k|^2 (Kabsch).
void kabsch(const std::vector<Vec3>& b, const std::vector<Vec3>& a, dem::Mat3& R, Vec3& t) {
  Vec3 mb = Vec3::Zero(), ma = Vec3::Zero();
  for (std::size_t k = 0; k < a.size(); ++k) { mb += b[k]; ma += a[k]; }
  mb /= real(a.size());
  ma /= real(a.size());
  dem::Mat3 H = dem::Mat3::Zero();
  for (std::size_t k = 0; k < a.size(); ++k) H += (b[k] - mb) * (a[k] - ma).transpose();
  Eigen::JacobiSVD<dem::Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  dem::Mat3 D = dem::Mat3::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  R = svd.matrixV() * D * svd.matrixU().transpose();
  t = ma - R * mb;
}

struct Options {
  std::string data, dump, tpl, write_dump;
  long steps = 1000;
  long settle_steps = 0;
  real dt = 2e-6, settle_dt = 5e-6, skin = 2e-4;
  real diameter = 2e-3, density = 1500;
  real clump_mass = 0;  // > 0: density chosen so that each clump has this mass
  real zhi = 0;         // > 0: lid height override
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) fail("missing value after " + k);
      return argv[++i];
    };
    if (k == "--data") o.data = val();
    else if (k == "--dump") o.dump = val();
    else if (k == "--template") o.tpl = val();
    else if (k == "--write-dump") o.write_dump = val();
    else if (k == "--steps") o.steps = std::stol(val());
    else if (k == "--settle-steps") o.settle_steps = std::stol(val());
    else if (k == "--dt") o.dt = std::stod(val());
    else if (k == "--settle-dt") o.settle_dt = std::stod(val());
    else if (k == "--skin") o.skin = std::stod(val());
    else if (k == "--diameter") o.diameter = std::stod(val());
    else if (k == "--density") o.density = std::stod(val());
    else if (k == "--clump-mass") o.clump_mass = std::stod(val());
    else if (k == "--zhi") o.zhi = std::stod(val());
    else if (k == "-h" || k == "--help") {
      std::puts("usage: dem_throughput (--data FILE | --dump FILE) [--template FILE] [--steps N] "
                "[--dt S] [--skin M] [--settle-steps N] [--settle-dt S] [--write-dump FILE] "
                "[--clump-mass KG] [--diameter M] [--density KG/M3] [--zhi M]");
      std::exit(0);
    } else fail("unknown option " + k);
  }
  if (o.data.empty() == o.dump.empty()) fail("give exactly one of --data or --dump");
  return o;
}

// e of the linear spring-dashpot with damping ratio zeta.
real restitution_of(real zeta) { return std::exp(-dem::pi * zeta / std::sqrt(1 - zeta * zeta)); }
real zeta_of(real e) {
  const real l = std::log(e);
  return -l / std::sqrt(dem::pi * dem::pi + l * l);
}

// VmRSS or VmHWM of this process [kB] from /proc/self/status (0 if unavailable).
long status_kb(const char* key) {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::strlen(key) + 1);
  return 0;
}

template <class T>
std::size_t bytes(const std::vector<T>& v) { return v.capacity() * sizeof(T); }

std::size_t particle_bytes(const dem::ParticleSystem& p) {
  const auto& s = p.spheres;
  const auto& c = p.clumps;
  return bytes(s.position) + bytes(s.velocity) + bytes(s.angular_velocity) + bytes(s.force) +
         bytes(s.torque) + bytes(s.radius) + bytes(s.body_mass) + bytes(s.inverse_inertia) +
         bytes(s.material) + bytes(s.clump) + bytes(s.body_offset) + bytes(c.position) +
         bytes(c.velocity) + bytes(c.force) + bytes(c.torque) + bytes(c.angular_momentum) +
         bytes(c.orientation) + bytes(c.principal_inertia) + bytes(c.mass) +
         bytes(c.first_member) + bytes(c.n_members) + bytes(c.shape);
}

void write_dump(const std::string& path, const dem::ParticleSystem& p, const std::vector<long>& ids,
                const std::vector<long>& mols, const Vec3& lo, const Vec3& hi, std::uint64_t step) {
  std::ofstream f(path);
  f.precision(9);
  f << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << p.n_spheres()
    << "\nITEM: BOX BOUNDS ff ff ff\n";
  for (int d = 0; d < 3; ++d) f << lo[d] << " " << hi[d] << "\n";
  const bool clumps = p.n_clumps() > 0;
  f << (clumps ? "ITEM: ATOMS id mol x y z\n" : "ITEM: ATOMS id x y z\n");
  for (std::size_t i = 0; i < p.n_spheres(); ++i) {
    const Vec3& x = p.spheres.position[i];
    f << ids[i] << " ";
    if (clumps) f << mols[i] << " ";
    f << x.x() << " " << x.y() << " " << x.z() << "\n";
  }
}

int run(int argc, char** argv) {
  const long rss_baseline_kb = status_kb("VmRSS");  // libraries, before any particle data
  const Options o = parse(argc, argv);
  Bed bed = o.data.empty() ? read_dump(o.dump, o.diameter, o.density)
                           : read_data(o.data, o.diameter, o.density);
  const bool clump_mode = !o.tpl.empty();
  if (clump_mode && !bed.has_mol) fail("--template needs a data/dump file with molecule ids");

  // --- Clump template (principal frame) and per-clump density.
  dem::ClumpTemplate tpl;
  dem::Mat3 tpl_rot = dem::Mat3::Identity();
  Vec3 tpl_centroid = Vec3::Zero();
  std::vector<dem::MemberSphere> tpl_input;
  if (clump_mode) {
    tpl_input = read_template(o.tpl);
    tpl = dem::ClumpTemplate::from_spheres(tpl_input, 400, &tpl_rot, &tpl_centroid);
  }
  real density = bed.atoms.front().density;
  if (clump_mode && o.clump_mass > 0) density = o.clump_mass / tpl.volume;

  // --- Materials: per-body stiffness 2 k (series of equal values = k for the contact).
  const real kn = 1e4, kt = 2.0 / 7.0 * kn, mu = 0.27, e_pp = 0.5;
  const real zeta_wall = zeta_of(e_pp) / std::sqrt(2.0);  // c_wall = m_pp* gamma_n = c_pp
  const real e_wall = restitution_of(zeta_wall);
  dem::MaterialTable materials;
  dem::Material particle;
  particle.name = "particle";
  particle.density = density;
  particle.normal_stiffness = 2 * kn;
  particle.tangential_stiffness = 2 * kt;
  particle.friction = mu;
  particle.restitution = e_pp;
  particle.rolling_friction = 0;
  particle.tangential_damping_ratio = 0.5;
  dem::Material wall = particle;
  wall.name = "wall";
  const auto pm = materials.add(particle);
  const auto wm = materials.add(wall);
  dem::PairOverride wall_pair;  // fields set by name: the struct may grow
  wall_pair.material_a = "particle";
  wall_pair.material_b = "wall";
  wall_pair.friction = mu;
  wall_pair.restitution = e_wall;
  materials.add_override(wall_pair);
  materials.finalize();

  // --- Bodies.
  dem::ParticleSystem system(materials);
  std::vector<long> ids, mols;  // per sphere, in system order
  double fit_rms = 0;
  if (!clump_mode) {
    for (const auto& a : bed.atoms) {
      system.add_sphere(a.x, 0.5 * a.diameter, pm);
      ids.push_back(a.id);
      mols.push_back(0);
    }
  } else {
    // Group by molecule, members in id order (= template order of gen_clumps.py / LIGGGHTS).
    std::map<long, std::vector<const Atom*>> by_mol;
    for (const auto& a : bed.atoms) by_mol[a.mol].push_back(&a);
    // Template members in the principal frame, in input order.
    std::vector<Vec3> b;
    for (const auto& m : tpl.members) b.push_back(m.centre);
    std::size_t n_fit = 0;
    for (const auto& [m, list] : by_mol) {
      if (list.size() != b.size())
        fail(dem::cat("molecule ", m, " has ", list.size(), " spheres, template ", b.size()));
      std::vector<Vec3> a;
      for (const Atom* p : list) a.push_back(p->x);
      dem::Mat3 R;
      Vec3 t;
      kabsch(b, a, R, t);
      for (std::size_t k = 0; k < a.size(); ++k) {
        fit_rms += (t + R * b[k] - a[k]).squaredNorm();
        ++n_fit;
      }
      system.add_clump(tpl, 0, t, dem::Quat(R), pm);
      for (const Atom* p : list) {
        ids.push_back(p->id);
        mols.push_back(m);
      }
    }
    fit_rms = std::sqrt(fit_rms / double(n_fit));
  }

  const Vec3 size = bed.hi - bed.lo;
  if (bed.lo.norm() > 1e-12) fail("the box must start at the origin (lo = 0 0 0)");
  bed.atoms = {};  // the input copy is not part of the simulation's memory
  const real height = o.zhi > 0 ? o.zhi : size.z();
  std::vector<dem::Wall> walls = dem::make_box(size.x(), size.y(), height, wm, /*lid=*/true);

  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  std::printf("engine = anode-dem\nthreads = %d\nspheres = %zu\nclumps = %zu\n", threads,
              system.n_spheres(), system.n_clumps());
  std::printf("box = %.6g %.6g %.6g\n", size.x(), size.y(), height);
  std::printf("pair kn = %.6g kt = %.6g e = %.6g e_wall = %.6g (zeta %.6g / %.6g)\n",
              materials.pair(pm, pm).normal_stiffness, materials.pair(pm, pm).tangential_stiffness,
              e_pp, e_wall, zeta_of(e_pp), zeta_wall);
  if (clump_mode)
    std::printf("clump volume = %.6g m3 (sum of spheres %.6g), mass = %.6g kg, density = %.6g, "
                "template fit rms = %.3g m\n",
                tpl.volume, 10 * dem::sphere_volume(tpl.members[0].radius), density * tpl.volume,
                density, fit_rms);

  // --- Optional settling (separate Simulation with its own time step).
  if (o.settle_steps > 0) {
    dem::SimulationSettings ss;
    ss.time_step = o.settle_dt;
    ss.skin = o.skin;
    dem::Simulation settle(system, walls, ss);
    settle.setup();
    const auto t0 = std::chrono::steady_clock::now();
    const long every = std::max(1L, o.settle_steps / 10);
    for (long k = 1; k <= o.settle_steps; ++k) {
      settle.step();
      if (k % every == 0)
        std::printf("settle step %ld  t = %.4f s  KE = %.4g J\n", k, settle.time(),
                    system.kinetic_energy());
      std::fflush(stdout);
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("settle seconds = %.3f\n", sec);
    // Rest the bed: zero velocities (as the dump -> data conversion does for the peers).
    for (auto& v : system.spheres.velocity) v.setZero();
    for (auto& v : system.spheres.angular_velocity) v.setZero();
    for (auto& v : system.clumps.velocity) v.setZero();
    for (auto& v : system.clumps.angular_momentum) v.setZero();
    if (system.n_clumps()) system.update_members();
  }
  if (!o.write_dump.empty() && o.steps == 0) {
    write_dump(o.write_dump, system, ids, mols, bed.lo, Vec3(size.x(), size.y(), height), 0);
  }
  if (o.steps == 0) return 0;

  // --- Timed run.
  dem::SimulationSettings settings;
  settings.time_step = o.dt;
  settings.skin = o.skin;
  // check_interval keeps its default (a NaN/inf scan every 100 steps), as in production runs.
  dem::Simulation sim(system, walls, settings);
  const auto s0 = std::chrono::steady_clock::now();
  sim.setup();
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  const real ke0 = system.kinetic_energy();
  const std::size_t builds0 = sim.neighbors().n_builds();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < o.steps; ++k) sim.step();
  const double loop = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t rebuilds = sim.neighbors().n_builds() - builds0;
  sim.check_state();

  // Touching contacts, counted from the neighbour list (Simulation::contacts() would allocate a
  // record per contact and inflate the peak RSS that /usr/bin/time reports).
  std::size_t pair_contacts = 0, wall_contacts = 0;
  const auto& sp = system.spheres;
  const auto& nl = sim.neighbors();
  for (std::size_t p = 0; p < nl.n_pairs(); ++p) {
    const auto i = nl.first()[p], j = nl.second()[p];
    const real rs = sp.radius[i] + sp.radius[j];
    if ((sp.position[i] - sp.position[j]).squaredNorm() < rs * rs) ++pair_contacts;
  }
  for (std::size_t w = 0; w < sim.walls().size(); ++w)
    for (const auto i : nl.wall_spheres(w))
      if (const auto c = sim.walls()[w].contact(sp.position[i], sp.radius[i]); c && c->overlap > 0)
        ++wall_contacts;
  real zmax = -1e300;
  for (std::size_t i = 0; i < system.n_spheres(); ++i) zmax = std::max(zmax, sp.position[i].z());
  const std::size_t nl_bytes = sim.neighbors().memory_bytes();
  const std::size_t p_bytes = particle_bytes(system);
  const double n = double(system.n_spheres());
  std::printf("steps = %ld\ndt = %.6g\nskin = %.6g\nsetup seconds = %.3f\n", o.steps, o.dt,
              sim.settings().skin, setup_s);
  std::printf("loop seconds = %.4f\n", loop);
  std::printf("M particle-steps/s = %.4f\n", n * double(o.steps) / loop / 1e6);
  std::printf("pair contacts = %zu\nwall contacts = %zu\ncontacts per sphere (2 pairs + walls)/N = %.4f\n",
              pair_contacts, wall_contacts, (2.0 * double(pair_contacts) + double(wall_contacts)) / n);
  std::printf("neighbour pairs = %zu\nneighbour rebuilds = %zu\n", sim.neighbors().n_pairs(), rebuilds);
  std::printf("kinetic energy start = %.4g J end = %.4g J\nzmax = %.6g\n", ke0,
              system.kinetic_energy(), zmax);
  std::printf("neighbour list bytes = %zu\nparticle array bytes = %zu\n", nl_bytes, p_bytes);
  std::printf("bytes per sphere = %.1f\n", double(nl_bytes + p_bytes) / n);
  const long hwm = status_kb("VmHWM");
  std::printf("rss baseline kB = %ld\npeak rss kB = %ld\npeak rss above baseline per sphere = %.1f\n",
              rss_baseline_kb, hwm, double(hwm - rss_baseline_kb) * 1024.0 / n);
  if (!o.write_dump.empty())
    write_dump(o.write_dump, system, ids, mols, bed.lo, Vec3(size.x(), size.y(), height),
               sim.step_count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_throughput: %s\n", e.what());
    return 2;
  }
}
