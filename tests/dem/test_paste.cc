// Coke/pitch paste samples (thesis section 7.7.2): random clumps in the DSR disc, hcp pitch,
// the thesis rule (elements overlapping a clump by more than 0.02 mm deleted, lighter overlaps
// shrunk to R = 0.04 mm, then consolidation) checked against an independent recount of the
// lattice; the centre rule (the default) for volume conservation and, in the DSR, for the
// stiffening by bonded rigid inclusions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "dem/core/error.h"
#include "dem/particles/clump_library.h"
#include "dem/particles/particle_system.h"
#include "dem/scenes/paste.h"
#include "dem/scenes/pitch_compaction.h"

namespace dem {
namespace {

// Three irregular clumps of 6-9 spheres (random, fixed seed), any scale: the generator
// resizes them to volume-equivalent diameters in the recipe's range.
std::vector<ClumpTemplate> random_shapes() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<ClumpTemplate> shapes;
  for (int s = 0; s < 3; ++s) {
    std::vector<MemberSphere> members;
    for (int k = 0; k < 6 + s; ++k) members.push_back({Vec3(0.6 * u(rng), 0.4 * u(rng), 0.3 * u(rng)), 0.5 + 0.2 * u(rng)});
    shapes.push_back(ClumpTemplate::from_spheres(members, 120));
  }
  return shapes;
}

DsrSample small_sample() {
  DsrSample sample;
  sample.diameter = 2.4e-3;
  sample.height = 0.9e-3;
  sample.pitch.normal = {1231, 721, 24.8, 11.85};  // pitch 150 C, table 8.4
  sample.pitch.tangential = sample.pitch.normal;
  return sample;
}

// The thesis's rule of section 7.7.2 (the tests below that check it name it explicitly).
PasteRecipe recipe(double w) {
  PasteRecipe p;
  p.overlap_rule = PasteOverlapRule::thesis;
  p.coke_mass_fraction = w;
  p.shapes = random_shapes();
  p.diameter_min = 0.297e-3;
  p.diameter_max = 0.45e-3;
  p.seed = 3;
  return p;
}

double overlap_with_clumps(const DsrDisc& d, const Vec3& x, double r) {
  double largest = -1e300;
  for (std::size_t c = 0; c < d.clump_shapes.size(); ++c)
    for (const auto& m : d.clump_shapes[c].members)
      largest = std::max(largest, r + m.radius - (x - (d.clump_positions[c] + d.clump_orientations[c] * m.centre)).norm());
  return largest;
}

TEST(VerificationPaste, GeneratedPasteHasTheMassFractionAndTheOverlapRule) {
  const DsrSample sample = small_sample();
  const DsrDisc lattice = build_pitch_disc(sample);
  const double cell = std::pow(lattice.lattice_spacing, 3) / std::sqrt(2.0);
  for (double w : {0.1, 0.3}) {
    const PasteRecipe p = recipe(w);
    PasteReport report;
    const DsrDisc paste = generate_paste(sample, p, &report);
    ASSERT_GT(paste.clump_shapes.size(), 0u);

    // Independent recount: every lattice site is deleted (overlap > 0.02 mm), shrunk to
    // 0.04 mm (0 < overlap <= 0.02 mm) or kept whole, in lattice order.
    std::size_t next = 0, full = 0, shrunk = 0;
    for (std::size_t i = 0; i < lattice.sphere_centres.size(); ++i) {
      const double ov = overlap_with_clumps(paste, lattice.sphere_centres[i], sample.element_radius);
      if (ov > p.delete_overlap) continue;
      ASSERT_LT(next, paste.sphere_centres.size());
      EXPECT_EQ(paste.sphere_centres[next], lattice.sphere_centres[i]);
      EXPECT_EQ(paste.sphere_radii[next], ov > 0 ? p.shrunk_radius : sample.element_radius) << "site " << i;
      (ov > 0 ? shrunk : full) += 1;
      ++next;
    }
    EXPECT_EQ(next, paste.sphere_centres.size());
    // No element overlaps a clump by more than the limit (after shrinking, none touches one).
    for (std::size_t i = 0; i < paste.sphere_centres.size(); ++i)
      EXPECT_LE(overlap_with_clumps(paste, paste.sphere_centres[i], paste.sphere_radii[i]), p.delete_overlap);
    // Clumps inside the disc and apart from one another.
    for (std::size_t c = 0; c < paste.clump_shapes.size(); ++c)
      for (const auto& m : paste.clump_shapes[c].members) {
        const Vec3 x = paste.clump_positions[c] + paste.clump_orientations[c] * m.centre;
        EXPECT_LE(std::hypot(x.x(), x.y()) + m.radius, paste.radius * (1 + 1e-12));
        EXPECT_GE(x.z() - m.radius, -1e-15);
        EXPECT_LE(x.z() + m.radius, paste.gap * (1 + 1e-12));
        for (std::size_t o = 0; o < c; ++o)
          for (const auto& q : paste.clump_shapes[o].members)
            EXPECT_GE((x - (paste.clump_positions[o] + paste.clump_orientations[o] * q.centre)).norm(),
                      m.radius + q.radius);
      }
    // Mass fraction: pitch cells (shrunk ones by (0.04/0.08)^3) and coke union volumes.
    double coke_volume = 0, largest_clump = 0;
    for (const auto& s : paste.clump_shapes) {
      coke_volume += s.volume;
      largest_clump = std::max(largest_clump, s.volume);
    }
    const double mc = sample.coke_density * coke_volume;
    const double mp = sample.density * cell * (full + shrunk * std::pow(p.shrunk_radius / sample.element_radius, 3));
    const double fraction = mc / (mc + mp);
    EXPECT_NEAR(report.mass_fraction, fraction, 1e-12);
    // Within half the mass share of the largest clump (the generator stops at the closest count).
    const double one_clump = sample.coke_density * largest_clump / (mc + mp);
    EXPECT_NEAR(fraction, w, 0.5 * one_clump + 1e-12) << "target " << w;
    std::printf("paste w = %.2f: %zu clumps, %zu sites, %zu deleted, %zu shrunk, mass fraction %.4f "
                "(one clump %.4f), coke volume fraction %.4f, cavity fraction %.4f\n",
                w, report.clumps, report.lattice_sites, report.deleted, report.shrunk, report.mass_fraction,
                one_clump, report.coke_volume_fraction, report.cavity_fraction);
  }
}

TEST(VerificationPaste, ConsolidationClosesTheGapAroundTheClumps) {
  const DsrSample sample = small_sample();
  PasteRecipe p = recipe(0.2);
  p.consolidation_time = 0.002;  // short (the test's budget): ~2 shear-wave crossings of the gap
  p.hold_time = 0.0005;
  PasteReport report;
  const DsrDisc generated = generate_paste(sample, p, &report);
  std::size_t touching_before = 0;
  EXPECT_LE(largest_pitch_clump_overlap(generated, &touching_before), 0);  // shrunk: no element touches
  EXPECT_EQ(touching_before, 0u);
  const DsrDisc paste = consolidate_paste(generated, sample, p, &report);
  // The plate travelled by the cavity strain (to within one step's travel).
  EXPECT_GT(report.consolidation_strain, 0.01);
  EXPECT_NEAR(paste.gap / generated.gap, 1 - report.consolidation_strain, 1e-3);
  // Pitch now wets the coke: elements touch the clumps' surfaces (several per clump), and no
  // element's centre has been pushed inside a coke sphere.
  EXPECT_GT(report.pitch_coke_contacts, 3 * report.clumps);
  EXPECT_LT(report.max_overlap_consolidated, sample.element_radius);
  // Few elements squeezed out through a plate or the rim, and none left outside.
  EXPECT_LT(report.expelled, paste.sphere_centres.size() / 50 + 1);
  for (const Vec3& x : paste.sphere_centres) {
    EXPECT_GT(x.z(), 0);
    EXPECT_LT(x.z(), paste.gap);
  }
  std::printf("consolidation: strain %.4f, gap %.4f -> %.4f mm, %zu steps, %zu pitch-coke contacts on %zu clumps, "
              "max overlap %.4f mm, %zu expelled\n",
              report.consolidation_strain, 1e3 * generated.gap, 1e3 * paste.gap, report.consolidation_steps,
              report.pitch_coke_contacts, report.clumps, 1e3 * report.max_overlap_consolidated, report.expelled);
}

// Centre rule: a lattice site is coke if its centre lies inside a clump, pitch otherwise, so
// the deleted cells hold the coke volume (to the discreteness of the lattice at the clump
// surfaces) and no cavity is left; the elements touching a clump are kept whole.
TEST(VerificationPaste, CentreRuleConservesTheVolume) {
  const DsrSample sample = small_sample();
  const DsrDisc lattice = build_pitch_disc(sample);
  const double cell = std::pow(lattice.lattice_spacing, 3) / std::sqrt(2.0);
  for (double w : {0.1, 0.3}) {
    PasteRecipe p = recipe(w);
    p.overlap_rule = PasteOverlapRule::centre;
    PasteReport report;
    const DsrDisc paste = generate_paste(sample, p, &report);
    double coke_volume = 0;
    for (const auto& s : paste.clump_shapes) coke_volume += s.volume;
    std::size_t next = 0, deleted = 0, touching = 0;
    for (std::size_t i = 0; i < lattice.sphere_centres.size(); ++i) {
      const double ov = overlap_with_clumps(paste, lattice.sphere_centres[i], sample.element_radius);
      if (ov > sample.element_radius) {  // centre inside a member sphere
        ++deleted;
        continue;
      }
      ASSERT_LT(next, paste.sphere_centres.size());
      EXPECT_EQ(paste.sphere_centres[next], lattice.sphere_centres[i]);
      EXPECT_EQ(paste.sphere_radii[next], sample.element_radius);
      touching += ov > 0;
      ++next;
    }
    EXPECT_EQ(next, paste.sphere_centres.size());
    // The pitch layers at the plates are whole (the plates grip pitch everywhere).
    double z_low = 1e300, z_high = -1e300;
    for (const Vec3& x : lattice.sphere_centres) {
      z_low = std::min(z_low, x.z());
      z_high = std::max(z_high, x.z());
    }
    std::size_t plate_sites = 0, plate_kept = 0;
    for (const Vec3& x : lattice.sphere_centres) plate_sites += x.z() == z_low || x.z() == z_high;
    for (const Vec3& x : paste.sphere_centres) plate_kept += x.z() == z_low || x.z() == z_high;
    EXPECT_EQ(plate_kept, plate_sites);
    EXPECT_EQ(deleted, report.deleted);
    EXPECT_EQ(touching, report.wetting);
    EXPECT_EQ(report.shrunk, 0u);
    EXPECT_NEAR(deleted * cell / coke_volume, 1, 0.1) << "w = " << w;
    EXPECT_LT(report.cavity_fraction, 0.01);
    EXPECT_NEAR(report.mass_fraction, w, 0.05);
    std::printf("centre rule w = %.2f: %zu clumps, %zu deleted cells / coke volume = %.4f, %zu kept touching, "
                "cavity fraction %.4f, phi %.4f\n",
                w, report.clumps, deleted, deleted * cell / coke_volume, touching, report.cavity_fraction,
                report.coke_volume_fraction);
  }
}

// Rigid inclusions bonded to a linear viscoelastic matrix stiffen it by a real factor (the
// correspondence principle): G'/G'0 = G''/G''0 >= 1 with the matrix's phase angle; for rigid
// spheres the Hashin-Shtrikman lower bound (2 + 3 phi)/(2 - 2 phi) > 1 (models/suspension.h).
// DSR at 6 Hz with xi = 10 (simulated at 60 Hz; docs/rheology.md section 5) of a 10 wt %
// centre-rule paste of the -30+50 clumps of meshes/coke with coke-pitch contacts at the rigid-partner limit, against the pure
// pitch disc of the same lattice (2.4 mm x 0.9 mm). The coke-coke / coke-plate springs are one
// pitch contact (not 100): they only set the paste's time step here, since a centre-rule clump
// touches no plate and at 10 wt % hardly another clump (each clump is a rigid body whatever
// k_c). (The thesis rule, each clump in a cavity, gives 0.08-0.3 of
// G'0 instead: docs/validation/rheology.md, "Pastes".)
TEST(VerificationPaste, BondedRigidInclusionsStiffenThePitchAtItsPhaseAngle) {
  DsrSample sample = small_sample();
  sample.coke_stiffness_ratio = 1;
  DsrTest test;
  test.frequency = 6;
  test.amplification = 10;
  test.time_step_fraction = 0.2;
  const DsrResult pitch = run_dsr(sample, test);
  PasteRecipe p = recipe(0.1);
  p.overlap_rule = PasteOverlapRule::centre;
  p.shapes = read_clump_library(std::string(ANODE_REFERENCE_DIR) + "/../../meshes/coke/-30+50").templates();
  PasteReport report;
  const DsrDisc paste = generate_paste(sample, p, &report);
  ASSERT_GT(report.clumps, 3u);
  const DsrResult r = run_dsr(paste, sample, test);
  const double storage = r.storage_modulus / pitch.storage_modulus, loss = r.loss_modulus / pitch.loss_modulus;
  EXPECT_GT(storage, 1.0);
  EXPECT_GT(loss, 1.0);
  EXPECT_NEAR(r.phase_angle / pitch.phase_angle, 1, 0.05);
  EXPECT_GT(r.coke_pitch_scale, 1.0);
  std::printf("6 Hz (xi 10): pitch G' %.2f Pa, delta %.3f deg, %zu steps; centre rule phi %.4f (%zu clumps, coke-pitch x "
              "%.3f, %zu steps): G'/G'0 %.4f, G''/G''0 %.4f, delta %.3f deg (HS %.4f)\n",
              pitch.storage_modulus, pitch.phase_angle * 180 / pi, pitch.steps, report.coke_volume_fraction, report.clumps,
              r.coke_pitch_scale, r.steps, storage, loss, r.phase_angle * 180 / pi,
              (2 + 3 * report.coke_volume_fraction) / (2 - 2 * report.coke_volume_fraction));
}

TEST(UnitPaste, BadRecipesAreRefused) {
  const DsrSample sample = small_sample();
  PasteRecipe p = recipe(0.2);
  p.shapes.clear();
  EXPECT_THROW(generate_paste(sample, p), InputError);
  p = recipe(0.7);
  EXPECT_THROW(generate_paste(sample, p), InputError);
  p = recipe(0.2);
  p.shrunk_radius = 0.1e-3;  // larger than the element
  EXPECT_THROW(generate_paste(sample, p), InputError);
  p = recipe(0.55);  // does not fit the small disc
  p.attempts_per_clump = 200;
  EXPECT_THROW(generate_paste(sample, p), InputError);
}

// ---- Vibro-compaction and pitch penetration (thesis section 8.6.3, dem/scenes/pitch_compaction.h)

CokePhase small_coke(double mass) {
  CokePhase c;
  c.shapes = random_shapes();
  c.diameter_min = 0.6e-3;
  c.diameter_max = 0.9e-3;
  c.mass = mass;
  return c;
}

BinderPhase pitch150(double radius, double mass) {
  BinderPhase b;
  b.burgers.normal = {1231, 721, 24.8, 11.85};  // table 8.4, 150 C
  b.burgers.tangential = b.burgers.normal;
  b.element_radius = radius;
  b.mass = mass;
  return b;
}

TEST(UnitCompaction, PorosityOfAKnownConfiguration) {
  // 20 spheres of R = 0.5 mm under a plate 4 mm above the floor of a 4 x 5 mm box.
  const double solid = 20 * 4.0 / 3.0 * pi * std::pow(0.5e-3, 3);
  EXPECT_NEAR(sample_porosity(solid, 4e-3 * 5e-3, 4e-3), 1 - 20 * (pi / 6) * 1e-9 / 80e-9, 1e-14);
  EXPECT_NEAR(sample_porosity(0, 1e-6, 1e-3), 1.0, 0);
  EXPECT_THROW(sample_porosity(solid, 1e-6, 0), InputError);
}

// A tiny mixture (3.2 x 3.2 mm box, ~10 grains of 0.7-1.0 mm, 60 elements of R = 0.2 mm) through
// the whole protocol: the sample is the one asked for (masses within one grain / one element),
// nothing is lost, the porosity is the definition applied to the final plate height, and the
// servo holds the top-plate stress over the last half of the vibration (one cycle).
TEST(VerificationCompaction, TinySampleKeepsItsMassAndTheServoHoldsTheStress) {
  CompactionBox box;
  box.width_x = box.width_y = 3.2e-3;
  box.height = 4e-3;
  const double coke_target = 6e-6, element_mass = 1310 * 4.0 / 3.0 * pi * std::pow(0.2e-3, 3);
  CokePhase coke = small_coke(coke_target);
  coke.diameter_min = 0.7e-3;
  coke.diameter_max = 1.0e-3;
  coke.contact_stiffness = 2e3;  // softer than the thesis's 1e4 N/m: a 2x longer time step
  const BinderPhase binder = pitch150(0.2e-3, 60 * element_mass);
  CompactionProtocol p;
  p.settle_time = 0.01;
  p.load_time = 0.02;
  p.top_stress = 0.05e6;
  p.vibration_time = 1.0 / 60;
  p.amplitude = 0.05e-3;
  const CompactionResult r = run_vibro_compaction(box, coke, binder, p);
  EXPECT_EQ(r.binder_elements, 60u);
  EXPECT_NEAR(r.binder_mass, 60 * element_mass, 1e-12 * element_mass);
  const double grain_max = coke.density * pi / 6 * std::pow(coke.diameter_max, 3);
  EXPECT_NEAR(r.coke_mass, coke_target, 0.5 * grain_max + 0.05 * coke_target);  // union volume of the scaled shapes
  EXPECT_GE(r.clumps, 5u);
  EXPECT_DOUBLE_EQ(r.total_mass_start, r.total_mass_end);
  EXPECT_EQ(r.outside, 0u);
  EXPECT_NEAR(r.porosity, 1 - (r.coke_volume + r.binder_volume) / (box.width_x * box.width_y * r.plate_height), 1e-12);
  EXPECT_NEAR(r.binder_volume, 60 * 4.0 / 3.0 * pi * std::pow(0.2e-3, 3), 1e-20);
  EXPECT_GT(r.porosity, 0.1);
  EXPECT_LT(r.porosity, 0.8);
  EXPECT_LT(r.plate_height, r.placement_height);  // the plate came down onto the bed
  EXPECT_NEAR(r.stress_mean / p.top_stress, 1, 0.05);
  std::printf("tiny compaction: %zu grains, %zu elements, porosity %.4f, stress %.4g +- %.3g Pa, %llu steps\n",
              r.clumps, r.binder_elements, r.porosity, r.stress_mean, r.stress_rms, (unsigned long long)r.steps);
}

TEST(UnitPenetration, CountsOnAKnownConfiguration) {
  MaterialTable m;
  Material coke;
  coke.name = "coke";
  Material pitch;
  pitch.name = "pitch";
  m.add(coke);
  m.add(pitch);
  m.finalize();
  ParticleSystem system(m, 1.0);
  // One grain of two member spheres R = 1 mm at z = 10 mm, x = 0 and 1.5 mm: layer 9 - 11 mm.
  const ClumpTemplate grain = ClumpTemplate::from_spheres({{Vec3(0, 0, 0), 1e-3}, {Vec3(1.5e-3, 0, 0), 1e-3}}, 200);
  system.add_clump(grain, 0, Vec3(0.75e-3, 0, 10e-3), Quat::Identity(), 0);
  const double r = 0.4e-3;
  system.add_sphere(Vec3(0, 0, 8.8e-3), r, 1);          // below the layer, touches member 0 (gap -0.2 mm)
  system.add_sphere(Vec3(0.75e-3, 0, 8.9e-3), r, 1);    // below, touches both members
  system.add_sphere(Vec3(-1.0e-3, 0, 9.5e-3), r, 1);    // penetrated, touches member 0
  system.add_sphere(Vec3(5e-3, 0, 9.5e-3), r, 1);       // penetrated, no contact
  system.add_sphere(Vec3(0, 0, 11.3e-3), r, 1);         // through the layer, touches member 0
  system.add_sphere(Vec3(0, 0, 5e-3), r, 1);            // far below
  std::size_t pen = 0, above = 0, pairs = 0, spheres = 0;
  count_penetration(system, 1, 9e-3, 11e-3, &pen, &above, &pairs, &spheres);
  EXPECT_EQ(pen, 3u);
  EXPECT_EQ(above, 1u);
  EXPECT_EQ(pairs, 4u);
  EXPECT_EQ(spheres, 5u);
}

// The tiny penetration sample: a 12 x 6 x 14 mm box, 3 grains in a 3 mm layer, 4.8 mm of pitch.
PenetrationSetup tiny_penetration() {
  PenetrationSetup s;
  s.box_x = 12e-3;
  s.box_y = 6e-3;
  s.box_z = 14e-3;
  s.grains = 3;
  s.grain_layer_centre = 7.5e-3;
  s.grain_layer_thickness = 3e-3;
  s.pitch_layer_thickness = 4.8e-3;
  return s;
}

// A small penetration test (pitch 150 C): the grains do not move, the plate moves up and pitch
// enters the layer.
TEST(VerificationPenetration, FixedGrainsStayFixedWhilePitchIsPushedIn) {
  PenetrationSetup s = tiny_penetration();
  s.duration = 0.1;
  CokePhase coke = small_coke(0);
  coke.diameter_min = 1.5e-3;
  coke.diameter_max = 2e-3;
  const PenetrationResult r = run_penetration(s, coke, pitch150(0.4e-3, 0));
  EXPECT_EQ(r.grains, 3u);
  EXPECT_GT(r.elements, 500u);
  EXPECT_LT(r.max_grain_displacement, 1e-9);
  EXPECT_GT(r.plate_height, 1e-3);
  EXPECT_GT(r.penetrated, 0u);
  EXPECT_GT(r.pitch_coke_contacts, 0u);
  std::printf("tiny penetration: %zu elements, penetrated %zu, contacts %zu, plate %.3g mm, grains moved %.3g m, %llu steps\n",
              r.elements, r.penetrated, r.pitch_coke_contacts, r.plate_height * 1e3, r.max_grain_displacement,
              (unsigned long long)r.steps);
}

// The stress push on the tiny sample with the lid at 10 mm: the plate runs at its cap (0.1 m/s)
// while the pitch (150 C) flows around the three fixed grains, meets the grains (the pitch alone
// carries about Km = 1.2 kPa, not 80), and the PI servo then holds 80 kPa on the grains for
// 0.03 s: mean within 1 %, every step within 5 %, the plate at rest on the grains, and the
// grains moved by less than 10 nm (2.5e-5 element radii) under the 5.8 N.
TEST(VerificationPenetration, StressPushHoldsTheTargetWhileGrainsStayFixed) {
  PenetrationSetup s = tiny_penetration();
  s.box_z = 10e-3;
  s.push = PenetrationSetup::Push::stress;
  s.top_stress = 80e3;
  s.duration = 0.3;
  s.max_plate_speed = 0.1;
  s.hold_time = 0.03;
  s.stress_tolerance = 0.05;
  CokePhase coke = small_coke(0);
  coke.diameter_min = 1.5e-3;
  coke.diameter_max = 2e-3;
  const PenetrationResult r = run_penetration(s, coke, pitch150(0.4e-3, 0));
  EXPECT_GT(r.reach_time, 0);
  EXPECT_LT(r.reach_time, s.duration);
  EXPECT_NEAR(r.hold_time, s.hold_time, r.time_step);
  EXPECT_NEAR(r.hold_stress_mean / s.top_stress, 1, 0.01);
  EXPECT_LT(r.hold_stress_sd / s.top_stress, 0.01);
  EXPECT_EQ(r.hold_within_tolerance, 1.0);
  EXPECT_GT(r.hold_stress_min, 0.95 * s.top_stress);
  EXPECT_LT(r.hold_stress_max, 1.05 * s.top_stress);
  EXPECT_LT(std::abs(r.hold_plate_travel), 0.02e-3);
  EXPECT_GT(r.reach_plate_height, r.grain_bottom - 0.4e-3);  // the plate is at the grains
  EXPECT_LT(r.max_grain_displacement, 1e-8);
  EXPECT_GT(r.penetrated, 0u);
  EXPECT_GE(r.penetrated, r.reach_penetrated);
  std::printf("tiny stress push: reached %.4g Pa at t = %.4g s (plate %.4g mm), held %.4g s: %.4g +- %.3g Pa "
              "(%.1f %% within 5 %%), crept %.3g mm, penetrated %zu, contacts %zu, grains moved %.3g m\n",
              s.top_stress, r.reach_time, r.reach_plate_height * 1e3, r.hold_time, r.hold_stress_mean,
              r.hold_stress_sd, 100 * r.hold_within_tolerance, r.hold_plate_travel * 1e3, r.penetrated,
              r.pitch_coke_contacts, r.max_grain_displacement);
}

// Bad input of the stress push: a negative target or no hold is refused before anything runs
// (InputError); 80 kPa (65 Km at 150 C: only the fixed grains can carry it) with an approach too
// short for the plate to reach the grains (0.1 m/s for 0.02 s: 2 mm, grains from 6 mm) stops
// with a SimulationError that names the largest stress reached.
TEST(UnitPenetration, StressPushRefusesANegativeOrUnreachableTarget) {
  CokePhase coke = small_coke(0);
  coke.diameter_min = 1.5e-3;
  coke.diameter_max = 2e-3;
  PenetrationSetup s = tiny_penetration();
  s.push = PenetrationSetup::Push::stress;
  s.top_stress = -80e3;
  EXPECT_THROW(run_penetration(s, coke, pitch150(0.4e-3, 0)), InputError);
  s.top_stress = 80e3;
  s.hold_time = 0;
  EXPECT_THROW(run_penetration(s, coke, pitch150(0.4e-3, 0)), InputError);
  s.hold_time = 0.01;
  s.box_z = 10e-3;
  s.max_plate_speed = 0.1;
  s.duration = 0.02;
  try {
    run_penetration(s, coke, pitch150(0.4e-3, 0));
    ADD_FAILURE() << "80 kPa on the tiny sample was reached in 0.02 s";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("did not reach 80 kPa"), std::string::npos) << e.what();
    std::printf("unreachable: %s\n", e.what());
  }
}

}  // namespace
}  // namespace dem
