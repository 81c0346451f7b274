// The DEM contact network as a resistor network: a chain of grains between two plungers has the
// series conductance of its Hertz-sized Holm constrictions.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/constriction.h"
#include "coupling/contact_network.h"
#include "dem/core/error.h"
#include "dem/particles/material.h"
#include "dem/particles/particle_system.h"
#include "dem/scenes/container.h"

namespace coupling {
namespace {

TEST(UnitContactNetwork, HertzRadiusFormula) {
  // a^3 = 3 F R* / (4 E*): F = 1 N, R* = 1 mm, E* = 1 GPa -> a = (7.5e-13)^(1/3).
  EXPECT_NEAR(hertz_contact_radius(1.0, 1e-3, 1e9), std::cbrt(7.5e-13), 1e-18);
  EXPECT_EQ(hertz_contact_radius(-1.0, 1e-3, 1e9), 0.0);
}

TEST(VerificationContactNetwork, ChainBetweenPlungersIsSeriesOfConstrictions) {
  dem::MaterialTable materials;
  dem::Material grain;
  grain.name = "coke";
  grain.normal_stiffness = 2e4;  // contact k = 1e4 N/m (series), also against the walls
  grain.tangential_stiffness = 2e4;
  materials.add(grain);
  materials.finalize();
  dem::ParticleSystem system(materials);
  const double r = 1e-3, overlap = 1e-6;
  const int n = 5;
  for (int k = 0; k < n; ++k)
    system.add_sphere(dem::Vec3(1e-4, 0, r - overlap + k * (2 * r - overlap)), r, 0);
  const double top = (n - 1) * (2 * r - overlap) + 2 * r - 2 * overlap;
  std::vector<dem::Wall> walls;
  walls.emplace_back("floor", dem::PlaneGeometry{dem::Vec3::Zero(), dem::Vec3::UnitZ()}, 0);
  walls.emplace_back("plunger", dem::PlaneGeometry{dem::Vec3(0, 0, top), -dem::Vec3::UnitZ()}, 0);
  // An insulating side wall that every grain touches.
  walls.emplace_back("side", dem::CylinderGeometry{dem::Vec3::Zero(), dem::Vec3::UnitZ(), 1e-4 + r - overlap, -1, 1}, 0);
  dem::SimulationSettings settings;
  settings.gravity = dem::Vec3::Zero();
  dem::Simulation sim(system, std::move(walls), settings);
  sim.setup();
  ASSERT_EQ(sim.contacts().size(), std::size_t(2 * n + 1));  // 4 pairs, 2 plungers, 5 side

  GrainConduction g;
  g.resistivity = 5e-4;
  const ContactNetwork net = build_contact_network(sim, g, "plunger", "floor");
  ASSERT_EQ(net.n_grains, std::size_t(n));
  ASSERT_EQ(net.contacts.size(), std::size_t(n + 1)) << "side-wall contacts must not conduct";

  const double force = 1e4 * overlap;
  const double e_pp = g.youngs_modulus / (2 * (1 - g.poisson_ratio * g.poisson_ratio));
  const double e_pw = 1 / ((1 - 0.04) / g.youngs_modulus +
                           (1 - g.electrode_poisson_ratio * g.electrode_poisson_ratio) /
                               g.electrode_youngs_modulus);
  const double a_pp = std::cbrt(3 * force * (r / 2) / (4 * e_pp));
  const double a_pw = std::cbrt(3 * force * r / (4 * e_pw));
  const double resistance = (n - 1) * g.resistivity / (2 * a_pp) +
                            2 * (g.resistivity + g.electrode_resistivity) / (4 * a_pw);
  ResistorNetwork rn = net.resistor_network();
  rn.solve(1.0);
  EXPECT_NEAR(rn.effective_conductance() * resistance, 1, 1e-10);
  EXPECT_NEAR(net.mean_grain_contact_radius(), a_pp, 1e-9 * a_pp);

  GrainConduction geometric = g;
  geometric.radius_model = ContactRadiusModel::geometric_overlap;
  const ContactNetwork net2 = build_contact_network(sim, geometric, "plunger", "floor");
  EXPECT_NEAR(net2.mean_grain_contact_radius(), std::sqrt(r / 2 * overlap), 1e-6 * std::sqrt(r / 2 * overlap));
  EXPECT_THROW(build_contact_network(sim, g, "lid", "floor"), dem::InputError);

  // Bulk path: every grain adds beta rho / (2 r) to each of its contacts, i.e. beta rho / r per
  // grain with two contacts (the FE single-grain term of docs/conduction.md 6.4).
  GrainConduction bulk = g;
  bulk.bulk_coefficient = 0.3;
  ResistorNetwork rb = build_contact_network(sim, bulk, "plunger", "floor").resistor_network();
  rb.solve(1.0);
  EXPECT_NEAR(rb.effective_conductance() * (resistance + n * 0.3 * g.resistivity / r), 1, 1e-10);
  // Stress scaling: forces x s give radii x s^(1/3).
  GrainConduction scaled = g;
  scaled.force_scale = 8;
  EXPECT_NEAR(build_contact_network(sim, scaled, "plunger", "floor").mean_grain_contact_radius(),
              2 * a_pp, 1e-9 * a_pp);
}

}  // namespace
}  // namespace coupling
