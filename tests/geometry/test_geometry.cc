// dem_geometry: mesh integrals and STL I/O against exact volumes and sphericities (cube, sphere,
// prolate spheroid), the union area of overlapping spheres against its closed form, the grain
// generator (closed, self-intersection free, sphericity on target, deterministic) and the
// STL -> clump fit (volume error falls with the sphere count, clump stays inside, loader).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../scratch_dir.h"
#include "dem/core/error.h"
#include "dem/geometry/clump_fit.h"
#include "dem/geometry/grain_shapes.h"
#include "dem/geometry/mesh_io.h"
#include "dem/particles/clump_library.h"

namespace dem::geometry {
namespace {

namespace fs = std::filesystem;


// Exact surface area of a prolate spheroid with equatorial radius a < polar radius c.
real prolate_area(real a, real c) {
  const real e = std::sqrt(1 - a * a / (c * c));
  return 2 * pi * a * a * (1 + c / (a * e) * std::asin(e));
}

TEST(VerificationMesh, CubeThroughBinaryStlHasExactVolumeAreaAndSphericity) {
  const anode_test::ScratchDir dir_scratch("anode_test_geometry_cube");  // removed also after a failure
  const fs::path& dir = dir_scratch.path();
  write_binary_stl(make_box(Vec3(2, 2, 2)), dir / "cube.stl");
  const TriangleMesh cube = read_mesh(dir / "cube.stl", 0.5);  // scaled to a unit cube
  EXPECT_TRUE(cube.is_closed());
  EXPECT_EQ(cube.n_triangles(), 12u);
  EXPECT_NEAR(cube.volume(), 1, 1e-6);
  EXPECT_NEAR(cube.area(), 6, 1e-6);
  // psi = pi^(1/3) 6^(2/3) / 6 = 0.80600
  EXPECT_NEAR(cube.sphericity(), std::cbrt(pi) * std::pow(6.0, 2.0 / 3.0) / 6, 1e-6);
  EXPECT_NEAR(cube.sphericity(), 0.806, 5e-4);
  EXPECT_TRUE((cube.centroid() - Vec3(0.5, 0.5, 0.5)).norm() < 1e-6);
}

TEST(VerificationMesh, SubdividedSphereConvergesToSphereAtSecondOrder) {
  // The inscribed polyhedron's volume error falls like h^2: x4 per subdivision level.
  real previous = 0;
  for (int level = 2; level <= 5; ++level) {
    const TriangleMesh s = make_ellipsoid(Vec3(1, 1, 1), level);
    const real error = 1 - s.volume() / (four_thirds * pi);
    EXPECT_GT(error, 0);
    if (previous > 0) EXPECT_NEAR(previous / error, 4, 0.3) << level;
    previous = error;
    EXPECT_NEAR(s.sphericity(), 1, 3 * error);
  }
  EXPECT_LT(previous, 2e-3);
}

TEST(VerificationMesh, ProlateSpheroidMatchesClosedFormVolumeAndSphericity) {
  const real a = 1, c = 2;
  const anode_test::ScratchDir dir_scratch("anode_test_geometry_spheroid");  // removed also after a failure
  const fs::path& dir = dir_scratch.path();
  write_binary_stl(make_ellipsoid(Vec3(a, a, c), 5), dir / "spheroid.stl");
  const TriangleMesh m = read_mesh(dir / "spheroid.stl");
  ASSERT_TRUE(m.is_closed());
  const real volume = four_thirds * pi * a * a * c, area = prolate_area(a, c);
  EXPECT_NEAR(m.volume() / volume, 1, 2e-3);
  EXPECT_NEAR(m.area() / area, 1, 2e-3);
  EXPECT_NEAR(m.sphericity(), wadell_sphericity(volume, area), 1e-3);
}

TEST(UnitMesh, UnreadableAndOpenMeshesAreInputErrors) {
  EXPECT_THROW(read_mesh("/nonexistent/grain.stl"), InputError);
  const anode_test::ScratchDir dir_scratch("anode_test_geometry_bad");  // removed also after a failure
  const fs::path& dir = dir_scratch.path();
  std::ofstream(dir / "junk.stl") << "this is not an STL file";
  EXPECT_THROW(read_mesh(dir / "junk.stl"), InputError);
  TriangleMesh open = make_box(Vec3(1, 1, 1));
  open.triangles.pop_back();
  EXPECT_FALSE(open.is_closed());
  EXPECT_THROW(fit_clump(open, {}), InputError);
}

TEST(VerificationClump, UnionAreaOfTwoOverlappingSpheresMatchesClosedForm) {
  // Two unit spheres with centres d apart: A = 2 (4 pi - 2 pi h), cap height h = 1 - d / 2.
  for (const real d : {0.5, 1.0, 1.5}) {
    const std::vector<MemberSphere> s = {{Vec3(0, 0, 0), 1}, {Vec3(d, 0, 0), 1}};
    const real exact = 2 * (4 * pi - 2 * pi * (1 - d / 2));
    EXPECT_NEAR(sphere_union_area(s, 20000) / exact, 1, 1e-3) << d;
  }
  // One sphere inside another contributes nothing; apart they add.
  EXPECT_NEAR(sphere_union_area({{Vec3(0, 0, 0), 1}, {Vec3(0.2, 0, 0), 0.5}}, 4000), 4 * pi, 1e-9);
  EXPECT_NEAR(sphere_union_area({{Vec3(0, 0, 0), 1}, {Vec3(3, 0, 0), 1}}, 100), 8 * pi, 1e-9);
  const ClumpTemplate one = ClumpTemplate::from_spheres({{Vec3(0, 0, 0), 1}});
  EXPECT_NEAR(clump_sphericity(one), 1, 1e-3);
  const ClumpTemplate pair = ClumpTemplate::from_spheres({{Vec3(0, 0, 0), 1}, {Vec3(1, 0, 0), 1}});
  // V = 2 (4/3 pi) - lens, lens = pi (4 + d)(2 - d)^2 / 12 with d = 1.
  const real v = 2 * four_thirds * pi - pi * 5 / 12.0, a = 2 * (4 * pi - pi);
  EXPECT_NEAR(clump_sphericity(pair), wadell_sphericity(v, a), 2e-3);
}

TEST(VerificationClump, SphereMeshIsOneSphereAndEllipsoidErrorFallsWithCount) {
  ClumpFitOptions o;
  o.n_spheres = 1;
  const TriangleMesh sphere = make_ellipsoid(Vec3(1, 1, 1), 3);
  const ClumpFit one = fit_clump(sphere, o, "sphere");
  ASSERT_EQ(one.n_spheres(), 1u);
  // The inscribed sphere of the polyhedron: its radius is the smallest distance from the centre
  // to a face plane; the volume error is then that of the polyhedron (~1 %).
  real inradius = 1;
  for (const auto& t : sphere.triangles) {
    const Vec3 &a = sphere.vertices[t[0]], &b = sphere.vertices[t[1]], &c = sphere.vertices[t[2]];
    inradius = std::min(inradius, std::abs(a.dot((b - a).cross(c - a).normalized())));
  }
  EXPECT_NEAR(one.record.shape.members[0].radius / inradius, 1, 0.005);
  EXPECT_NEAR(one.record.volume_error(), 0, 0.03);
  EXPECT_NEAR(one.record.mesh_sphericity, 1, 1e-3);
  EXPECT_NEAR(one.record.clump_sphericity, 1, 1e-3);

  const TriangleMesh ellipsoid = make_ellipsoid(Vec3(2, 1, 0.6), 2);
  o.volume_samples = 4000;
  o.candidates = 500;
  real previous = -1;
  for (const int n : {2, 8, 32}) {
    o.n_spheres = n;
    const ClumpFit f = fit_clump(ellipsoid, o, "ellipsoid");
    EXPECT_EQ(f.n_spheres(), std::size_t(n));
    const real error = std::abs(f.record.volume_error());
    EXPECT_LT(f.record.volume_error(), 0.01) << "inscribed spheres cannot exceed the mesh";
    if (previous >= 0) EXPECT_LT(error, previous) << n;
    previous = error;
  }
  EXPECT_LT(previous, 0.20);  // inscribed spheres leave the rim of a flat ellipsoid empty
  // Tolerance mode adds spheres until the sampled deficit is met.
  o.mode = ClumpFitOptions::Mode::tolerance;
  o.tolerance = 0.10;
  const ClumpFit t = fit_clump(ellipsoid, o, "ellipsoid");
  EXPECT_TRUE(t.tolerance_met);
  EXPECT_GE(t.sample_coverage, 0.90);
  // The exact union volume agrees with the sampled coverage within the sampling error.
  EXPECT_LT(std::abs(t.record.volume_error()), o.tolerance + 0.05);
}

TEST(VerificationGrains, GeneratedGrainsAreClosedOnTargetAndDeterministic) {
  const auto lib = generate_grain_library(8, 0.62, 0.88, 3);
  ASSERT_EQ(lib.size(), 8u);
  for (std::size_t i = 0; i < lib.size(); ++i) {
    const auto& g = lib[i];
    EXPECT_TRUE(g.mesh.is_closed());
    EXPECT_FALSE(self_intersects(g.mesh));
    EXPECT_EQ(g.mesh.n_triangles(), 240u);
    EXPECT_NEAR(g.target_sphericity, 0.62 + 0.26 * (i + 0.5) / 8, 1e-12);
    EXPECT_TRUE(g.reached);
    EXPECT_NEAR(g.mesh.sphericity(), g.target_sphericity, 0.002);
    EXPECT_NEAR(g.mesh.equivalent_diameter(), 1, 1e-9);
    EXPECT_LT(g.mesh.centroid().norm(), 1e-9);
  }
  const auto again = generate_grain_library(8, 0.62, 0.88, 3);
  for (std::size_t i = 0; i < lib.size(); ++i)
    EXPECT_EQ(lib[i].mesh.vertices[7], again[i].mesh.vertices[7]);
  EXPECT_THROW(generate_grain(1, 1.5), InputError);
}

TEST(VerificationGrains, ClumpOfAGrainTracksItsSphericityAndLoadsBack) {
  const GrainShape g = generate_grain(42, 0.75);
  ClumpFitOptions o;
  o.n_spheres = 30;
  const ClumpFit f = fit_clump(g.mesh, o, "grain");
  EXPECT_EQ(f.n_spheres(), 30u);
  EXPECT_LT(f.record.volume_error(), 0);
  EXPECT_GT(f.record.volume_error(), -0.35);
  EXPECT_NEAR(f.record.clump_sphericity, f.record.mesh_sphericity, 0.08);

  // Library round trip: write clumps.csv / shapes.csv, read back, same mass properties.
  const anode_test::ScratchDir dir_scratch("anode_test_geometry_library");  // removed also after a failure
  const fs::path& dir = dir_scratch.path();
  ClumpLibrary lib;
  lib.shapes.push_back(f.record);
  write_clump_library(lib, dir);
  const ClumpLibrary back = read_clump_library(dir);
  ASSERT_EQ(back.shapes.size(), 1u);
  EXPECT_EQ(back.shapes[0].shape.members.size(), 30u);
  EXPECT_NEAR(back.shapes[0].shape.volume / f.record.shape.volume, 1, 1e-9);
  EXPECT_NEAR(back.shapes[0].clump_sphericity, f.record.clump_sphericity, 1e-9);
  EXPECT_NEAR(back.shapes[0].volume_error(), f.record.volume_error(), 1e-8);
  // Resizing to a body's volume: volume exact, inertia ~ length^5.
  const ClumpTemplate big = scaled_to_volume(back.shapes[0].shape, 8 * back.shapes[0].shape.volume);
  EXPECT_NEAR(big.volume / back.shapes[0].shape.volume, 8, 1e-9);
  EXPECT_NEAR(big.principal_inertia.x() / back.shapes[0].shape.principal_inertia.x(), 32, 1e-8);
  // Without shapes.csv the mass properties are integrated again.
  fs::remove(dir / "shapes.csv");
  const ClumpLibrary again = read_clump_library(dir / "clumps.csv");
  EXPECT_NEAR(again.shapes[0].shape.volume / f.record.shape.volume, 1, 0.01);

  // A directory of STL files converts on load.
  const anode_test::ScratchDir stl_scratch("anode_test_geometry_stl_library");  // removed also after a failure
  const fs::path& stl = stl_scratch.path();
  TriangleMesh mm = g.mesh;
  mm.scale(3);  // 3 mm grain
  write_binary_stl(mm, stl / "a.stl");
  write_binary_stl(make_ellipsoid(Vec3(1.5, 1, 1), 3), stl / "b.stl");
  o.n_spheres = 10;
  const ClumpLibrary converted = load_shape_library(stl, o, 1e-3);
  ASSERT_EQ(converted.shapes.size(), 2u);
  EXPECT_EQ(converted.shapes[0].name, "a");
  EXPECT_NEAR(converted.shapes[0].mesh_volume, pi / 6 * std::pow(3e-3, 3), 1e-12);

  // Malformed clump files name file, line and column.
  std::ofstream(dir / "clumps.csv") << "shape,name,sphere,x_m,y_m,z_m,radius_m\n0,a,0,0,0,0,-1\n";
  try {
    read_clump_library(dir);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("clumps.csv:2: column 7 (radius_m)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dem::geometry
