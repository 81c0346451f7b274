#include "dem/geometry/clump_fit.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Side_of_triangle_mesh.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <queue>
#include <set>
#include <random>

#include "cgal_mesh.h"
#include "dem/core/error.h"
#include "dem/geometry/mesh_io.h"

namespace dem::geometry {

namespace {

using detail::Kernel;
using detail::Point;
using detail::SurfaceMesh;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

real uniform01(std::mt19937_64& rng) { return real(rng() >> 11) * (1.0 / 9007199254740992.0); }

void check(const ClumpFitOptions& o, const std::string& name) {
  auto fail = [&](const std::string& what) { throw InputError(cat(name, ": clump fit: ", what)); };
  if (o.mode == ClumpFitOptions::Mode::count && (o.n_spheres < 1 || o.n_spheres > 100000))
    fail(cat("spheres = ", o.n_spheres, " must be in [1, 100000]"));
  if (o.mode == ClumpFitOptions::Mode::tolerance && !(o.tolerance > 0 && o.tolerance < 1))
    fail(cat("tolerance = ", o.tolerance, " must be in (0, 1)"));
  if (o.max_spheres < 1) fail(cat("max_spheres = ", o.max_spheres, " must be >= 1"));
  if (o.volume_samples < 100 || o.volume_samples > 10000000)
    fail(cat("volume_samples = ", o.volume_samples, " must be in [100, 1e7]"));
  if (o.candidates < 1) fail(cat("candidates = ", o.candidates, " must be >= 1"));
  if (o.quadrature_columns < 8) fail(cat("quadrature_columns = ", o.quadrature_columns, " must be >= 8"));
  if (o.area_points < 10) fail(cat("area_points = ", o.area_points, " must be >= 10"));
}

}  // namespace

ClumpFit fit_clump(const TriangleMesh& input, const ClumpFitOptions& options, const std::string& name) {
  check(options, name);
  if (!input.is_closed())
    throw InputError(cat(name, ": the mesh is not closed (every edge must belong to exactly two ",
                         "consistently oriented triangles); a clump needs a solid"));
  TriangleMesh mesh = input;
  mesh.orient_outward();
  const real volume = mesh.volume();
  if (!(volume > 0)) throw InputError(cat(name, ": the mesh encloses no volume"));

  const SurfaceMesh sm = detail::to_surface_mesh(mesh);
  Tree tree(faces(sm).first, faces(sm).second, sm);
  tree.accelerate_distance_queries();
  const CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel> side(sm);

  // 1. Interior samples on a jittered grid.
  const Vec3 lo = mesh.lower_corner(), hi = mesh.upper_corner();
  const real h = std::cbrt(volume / options.volume_samples);
  const Eigen::Vector3i n = ((hi - lo) / h).array().ceil().cast<int>().max(1);
  std::mt19937_64 rng(options.seed);
  std::vector<Vec3> samples;
  std::vector<std::int32_t> cell(std::size_t(n.x()) * n.y() * n.z(), -1);
  auto cell_index = [&](int i, int j, int k) { return (std::size_t(k) * n.y() + j) * n.x() + i; };
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const Vec3 jitter(uniform01(rng) - 0.5, uniform01(rng) - 0.5, uniform01(rng) - 0.5);
        const Vec3 p = lo + h * (Vec3(i + 0.5, j + 0.5, k + 0.5) + 0.5 * jitter);
        if (side(Point(p.x(), p.y(), p.z())) != CGAL::ON_BOUNDED_SIDE) continue;
        cell[cell_index(i, j, k)] = std::int32_t(samples.size());
        samples.push_back(p);
      }
  if (samples.size() < 10)
    throw InputError(cat(name, ": fewer than 10 interior sample points; is the mesh solid?"));

  // 2. Candidates: a deterministic random subset of the samples, radius = distance to surface.
  std::vector<std::size_t> order(samples.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  for (std::size_t i = order.size(); i > 1; --i)
    std::swap(order[i - 1], order[std::min<std::size_t>(std::size_t(uniform01(rng) * i), i - 1)]);
  order.resize(std::min<std::size_t>(order.size(), std::size_t(options.candidates)));
  std::vector<MemberSphere> candidate;
  std::vector<std::vector<std::uint32_t>> covers;
  std::set<std::array<int, 3>> seen;
  auto closest = [&](const Vec3& x) {
    const Point q = tree.closest_point(Point(x.x(), x.y(), x.z()));
    return Vec3(q.x(), q.y(), q.z());
  };
  // Push a centre away from its closest surface point while the inscribed radius grows: a hill
  // climb onto the medial axis, where the maximal inscribed spheres are centred. A step of
  // at most r/2 stays in the empty ball around x, hence inside the mesh.
  auto climb = [&](Vec3 x, real min_step) {
    Vec3 q = closest(x);
    real r = (x - q).norm();
    real step = 0.5;
    for (int it = 0; it < 64 && r > 0 && step > min_step; ++it) {
      const Vec3 y = x + step * (x - q);
      const Vec3 qy = closest(y);
      const real ry = (y - qy).norm();
      if (ry > r) {
        x = y, q = qy, r = ry;
      } else {
        step /= 2;
      }
    }
    return MemberSphere{x, r};
  };
  for (std::size_t c : order) {
    const MemberSphere climbed = climb(samples[c], 1.0 / 16);
    const Vec3 x = climbed.centre;
    const real r = climbed.radius;
    if (!(r > 0)) continue;
    // Candidates that climbed to the same place (within h/2) are one candidate.
    const Eigen::Vector3i key = ((x - lo) / (0.5 * h)).array().floor().cast<int>();
    if (!seen.insert({key.x(), key.y(), key.z()}).second) continue;
    std::vector<std::uint32_t> list;
    const Eigen::Vector3i a = ((x - Vec3::Constant(r) - lo) / h).array().floor().cast<int>().max(0);
    const Eigen::Vector3i b =
        ((x + Vec3::Constant(r) - lo) / h).array().floor().cast<int>().min(n.array() - 1);
    for (int k = a.z(); k <= b.z(); ++k)
      for (int j = a.y(); j <= b.y(); ++j)
        for (int i = a.x(); i <= b.x(); ++i) {
          const std::int32_t s = cell[cell_index(i, j, k)];
          if (s >= 0 && (samples[s] - x).squaredNorm() <= r * r) list.push_back(std::uint32_t(s));
        }
    candidate.push_back({x, r});
    covers.push_back(std::move(list));
  }

  // 3. Lazy greedy maximal coverage.
  const bool count_mode = options.mode == ClumpFitOptions::Mode::count;
  const std::size_t limit = std::size_t(count_mode ? options.n_spheres : options.max_spheres);
  std::vector<char> covered(samples.size(), 0);
  std::size_t n_covered = 0;
  std::priority_queue<std::pair<std::size_t, std::size_t>> queue;  // (gain bound, candidate)
  for (std::size_t c = 0; c < candidate.size(); ++c) queue.push({covers[c].size(), c});
  std::vector<MemberSphere> chosen;
  auto done = [&] {
    if (chosen.size() >= limit) return true;
    return !count_mode && real(samples.size() - n_covered) <= options.tolerance * samples.size();
  };
  while (!done() && !queue.empty()) {
    auto [bound, c] = queue.top();
    queue.pop();
    std::size_t gain = 0;
    for (auto s : covers[c]) gain += !covered[s];
    if (gain == 0) continue;
    if (!queue.empty() && gain < queue.top().first) {
      queue.push({gain, c});
      continue;
    }
    for (auto s : covers[c]) n_covered += !covered[s], covered[s] = 1;
    chosen.push_back(candidate[c]);
  }

  // Polish the chosen spheres with a finer climb (their radii only grow).
  for (auto& m : chosen) m = climb(m.centre, 1.0 / 1024);
  for (auto& m : chosen) m.radius *= 1 - 1e-9;  // strictly inside despite round-off

  ClumpFit fit;
  fit.sample_coverage = real(n_covered) / samples.size();
  fit.tolerance_met =
      count_mode || real(samples.size() - n_covered) <= options.tolerance * samples.size();
  fit.record.name = name;
  fit.record.shape = ClumpTemplate::from_spheres(chosen, options.quadrature_columns);
  fit.record.mesh_volume = volume;
  fit.record.mesh_sphericity = mesh.sphericity();
  fit.record.clump_sphericity = clump_sphericity(fit.record.shape, options.area_points);
  return fit;
}

ClumpLibrary load_shape_library(const std::filesystem::path& path, const ClumpFitOptions& options,
                                real mesh_unit) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw InputError(cat(path.string(), ": no such shape library"));
  if (fs::is_directory(path) && fs::exists(path / "clumps.csv")) return read_clump_library(path);
  if (fs::is_regular_file(path) && path.extension() == ".csv") return read_clump_library(path);
  std::vector<fs::path> files;
  if (fs::is_directory(path)) {
    for (const auto& e : fs::directory_iterator(path)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
      if (e.is_regular_file() && (ext == ".stl" || ext == ".obj" || ext == ".ply" || ext == ".off"))
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
      throw InputError(cat(path.string(), ": neither clumps.csv nor mesh files (*.stl, *.obj, *.ply, *.off)"));
  } else {
    files.push_back(path);
  }
  ClumpLibrary lib;
  for (const auto& f : files) {
    const TriangleMesh mesh = read_mesh(f, mesh_unit);
    lib.shapes.push_back(fit_clump(mesh, options, f.string()).record);
    lib.shapes.back().name = f.stem().string();
  }
  return lib;
}

}  // namespace dem::geometry
