// Recipe -> bodies (dem/particles/recipe.h): mass per fraction of every reference recipe within
// 1 %, the measured within-fraction distribution reproduced, determinism, the shape re-weighting
// and the errors for bad recipe files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../scratch_dir.h"
#include "dem/core/error.h"
#include "dem/particles/recipe.h"

namespace dem {
namespace {

namespace fs = std::filesystem;

fs::path reference_directory() {
  if (const char* env = std::getenv("ANODE_REFERENCE_DIR")) return env;
  return ANODE_REFERENCE_DIR;
}

fs::path write_file(const anode_test::ScratchDir& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ValidationRecipe, EveryReferenceRecipeMeetsItsMassPerFractionWithinOnePercent) {
  const auto catalogue = read_grain_catalogue(reference_directory());
  const auto recipes = read_recipes(reference_directory() / "recipes.csv");
  ASSERT_GE(recipes.size(), 6u);
  // 10 g (the DEM sample) for every recipe; 100 g (the ASTM sample) for the coarse ones (100 g of
  // Standard is ~1.9 million grains, a test of the same code path at 10x the time).
  for (const real sample : {0.010, 0.100}) {
    for (const auto& recipe : recipes) {
      if (sample > 0.05 && recipe.name != "S5") continue;
      PopulationOptions o;
      o.sample_mass = sample;
      o.seed = 7;
      const Population pop = generate_population(recipe, catalogue, o);
      ASSERT_EQ(pop.summary.size(), recipe.components.size());
      std::vector<real> mass(pop.summary.size(), 0.0);
      for (const auto& b : pop.bodies) {
        // Every body lies inside its fraction's sieve range and has the fraction's density.
        const SizeFraction& f = pop.fractions[b.fraction];
        ASSERT_GE(b.diameter, f.d_min * (1 - 1e-12));
        ASSERT_LE(b.diameter, f.d_max * (1 + 1e-12));
        ASSERT_NEAR(b.mass, f.apparent_density * b.volume(), 1e-12 * b.mass);
        mass[b.fraction] += b.mass;
      }
      for (std::size_t k = 0; k < pop.summary.size(); ++k) {
        const auto& s = pop.summary[k];
        EXPECT_NEAR(s.target_mass, recipe.components[k].mass_fraction * sample, 1e-15);
        EXPECT_LT(std::abs(s.relative_mass_error()), 0.01)
            << recipe.name << " " << s.fraction << " at " << sample << " kg";
        EXPECT_NEAR(mass[k], s.generated_mass, 1e-12 * mass[k]);
      }
      EXPECT_NEAR(pop.total_mass(), sample, 0.01 * sample);
    }
  }
}

TEST(ValidationRecipe, StandardRecipeAtTenGramsHasAboutTheGrainCountOfTheIssue) {
  // The issue estimates "about 190 000 grains in 10 g" for Standard: the count is dominated by
  // the -50+100 fines, 1.39 g of grains of ~0.22 mm at 1586 kg/m^3.
  const auto catalogue = read_grain_catalogue(reference_directory());
  const auto recipes = read_recipes(reference_directory() / "recipes.csv");
  PopulationOptions o;
  o.sample_mass = 0.010;
  const Population pop = generate_population(find_recipe(recipes, "Standard"), catalogue, o);
  // Analytic expectation of the count with d uniform in [a, b] per fraction:
  // N_f = M_f / (rho pi/6 E[d^3]), E[d^3] = (b^4 - a^4) / (4 (b - a)).
  real expected = 0;
  for (const auto& c : find_recipe(recipes, "Standard").components) {
    const auto& f = catalogue.fraction(c.fraction);
    const real ed3 = (std::pow(f.d_max, 4) - std::pow(f.d_min, 4)) / (4 * (f.d_max - f.d_min));
    expected += c.mass_fraction * o.sample_mass / (f.apparent_density * pi / 6 * ed3);
  }
  EXPECT_NEAR(double(pop.bodies.size()), expected, 0.02 * expected);
  EXPECT_GT(pop.bodies.size(), 100000u);
  EXPECT_LT(pop.bodies.size(), 300000u);
}

TEST(VerificationRecipe, MeasuredDistributionOfTable51IsReproduced) {
  // 200 g of -6+14 (about 15 000 bodies): the share of bodies per interval of table 5.1 must
  // match the printed percent within 4 binomial standard deviations, and the mean body mass
  // must match rho pi/6 E[d^3] of the table.
  const auto catalogue = read_grain_catalogue(reference_directory());
  ASSERT_TRUE(catalogue.has_distribution("-6+14"));
  const auto& table = catalogue.distributions.at("-6+14");
  PopulationOptions o;
  o.sample_mass = 0.200;
  o.seed = 3;
  const Population pop = generate_population(mono_fraction_recipe("-6+14"), catalogue, o);
  const real n = real(pop.bodies.size());
  ASSERT_GT(n, 10000);
  real ed3 = 0;
  for (const auto& i : table) {
    std::size_t count = 0;
    for (const auto& b : pop.bodies) count += b.diameter >= i.d_lo && b.diameter < i.d_hi;
    const real sigma = std::sqrt(n * i.number_fraction * (1 - i.number_fraction));
    EXPECT_NEAR(real(count), n * i.number_fraction, 4 * sigma + 1) << i.d_lo;
    ed3 += i.number_fraction * (std::pow(i.d_hi, 4) - std::pow(i.d_lo, 4)) / (4 * (i.d_hi - i.d_lo));
  }
  const real mean_mass = pop.total_mass() / n;
  const real expected = catalogue.fraction("-6+14").apparent_density * pi / 6 * ed3;
  EXPECT_NEAR(mean_mass, expected, 0.02 * expected);
}

TEST(VerificationRecipe, AssumedUniformDistributionHasTheMidpointMean) {
  const auto catalogue = read_grain_catalogue(reference_directory());
  PopulationOptions o;
  o.sample_mass = 0.002;
  const Population pop = generate_population(mono_fraction_recipe("-30+50"), catalogue, o);
  const auto& f = catalogue.fraction("-30+50");
  const real n = real(pop.bodies.size());
  real mean = 0;
  for (const auto& b : pop.bodies) mean += b.diameter / n;
  const real sigma = (f.d_max - f.d_min) / std::sqrt(12.0 * n);
  EXPECT_NEAR(mean, 0.5 * (f.d_min + f.d_max), 4 * sigma);
  // uniform_mass puts equal mass per diameter bin: the mass below the middle is about half.
  o.default_model = DiameterModel::uniform_mass;
  const Population heavy = generate_population(mono_fraction_recipe("-30+50"), catalogue, o);
  real below = 0;
  for (const auto& b : heavy.bodies) below += b.diameter < 0.5 * (f.d_min + f.d_max) ? b.mass : 0;
  EXPECT_NEAR(below / heavy.total_mass(), 0.5, 0.03);
}

TEST(UnitRecipe, DeterministicForASeed) {
  const auto catalogue = read_grain_catalogue(reference_directory());
  const auto recipes = read_recipes(reference_directory() / "recipes.csv");
  PopulationOptions o;
  o.sample_mass = 0.005;
  o.seed = 11;
  const auto& s1 = find_recipe(recipes, "S1");
  const Population a = generate_population(s1, catalogue, o);
  const Population b = generate_population(s1, catalogue, o);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_EQ(a.bodies[i].diameter, b.bodies[i].diameter);
    EXPECT_EQ(a.bodies[i].shape_index, b.bodies[i].shape_index);
    EXPECT_EQ(a.bodies[i].fraction, b.bodies[i].fraction);
  }
  o.seed = 12;
  const Population c = generate_population(s1, catalogue, o);
  EXPECT_NE(a.bodies.front().diameter, c.bodies.front().diameter);
}

TEST(UnitRecipe, ShapeReweightingReachesTheTargetMeanSphericity) {
  std::vector<real> psi;
  for (int i = 0; i < 60; ++i) psi.push_back(0.6 + 0.3 * i / 59.0);
  for (const real target : {0.65, 0.7, 0.8, 0.88}) {
    const auto p = tilted_shape_weights(psi, target);
    real mean = 0, sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) mean += p[i] * psi[i], sum += p[i];
    EXPECT_NEAR(sum, 1, 1e-12);
    EXPECT_NEAR(mean, target, 1e-9);
  }
  EXPECT_THROW(tilted_shape_weights(psi, 0.95), InputError);
  // Drawn through a population: the sample mean follows.
  const auto catalogue = read_grain_catalogue(reference_directory());
  PopulationOptions o;
  o.sample_mass = 0.02;
  o.shapes.n_shapes = 60;
  o.shapes.sphericity = psi;
  o.shapes.target_mean_sphericity = 0.7;
  const Population pop = generate_population(mono_fraction_recipe("-8+14"), catalogue, o);
  EXPECT_NEAR(pop.summary[0].mean_sphericity, 0.7, 0.01);
  for (const auto& b : pop.bodies) EXPECT_LT(b.shape_index, 60u);
}

TEST(UnitRecipe, SieveFractionsFromMeshNumbers) {
  const SizeFraction f = fraction_from_sieves("-4+6", 1377);
  EXPECT_DOUBLE_EQ(f.d_max, 4.76e-3);
  EXPECT_DOUBLE_EQ(f.d_min, 3.36e-3);
  EXPECT_THROW(fraction_from_sieves("4+6", 1377), InputError);
  EXPECT_THROW(fraction_from_sieves("-8+4", 1377), InputError);
  EXPECT_THROW(fraction_from_sieves("-4+7", 1377), InputError);
}

TEST(UnitRecipe, BadRecipeFilesNameFileLineAndColumn) {
  const anode_test::ScratchDir dir("anode_test_recipe");  // removed at the end, also after a failure
  const auto write_temp = [&](const std::string& name, const std::string& text) { return write_file(dir, name, text); };
  const std::string header = "# comment\nrecipe,w_4_8,w_8_14,vbd_g_cm3\n";
  const auto bad_number = write_temp("bad_number.csv", header + "A,60,40,\nB,50,abc,\n");
  std::string msg = error_of([&] { read_recipes(bad_number); });
  EXPECT_NE(msg.find(bad_number.string() + ":4: column 3 (w_8_14)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'abc' is not a finite number"), std::string::npos) << msg;

  const auto bad_sum = write_temp("bad_sum.csv", header + "A,60,30,\n");
  msg = error_of([&] { read_recipes(bad_sum); });
  EXPECT_NE(msg.find(":3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sum to 90"), std::string::npos) << msg;

  const auto negative = write_temp("negative.csv", header + "A,110,-10,\n");
  msg = error_of([&] { read_recipes(negative); });
  EXPECT_NE(msg.find(":3: column 2 (w_4_8)"), std::string::npos) << msg;

  const auto cells = write_temp("cells.csv", header + "A,60,40\n");
  msg = error_of([&] { read_recipes(cells); });
  EXPECT_NE(msg.find(":3: 3 cells, expected 4"), std::string::npos) << msg;

  const auto column = write_temp("column.csv", "recipe,w_4,vbd_g_cm3\nA,100,\n");
  msg = error_of([&] { read_recipes(column); });
  EXPECT_NE(msg.find("header column 2 'w_4'"), std::string::npos) << msg;

  EXPECT_NE(error_of([&] { read_recipes("/nonexistent/recipes.csv"); }).find("cannot open"),
            std::string::npos);

  const auto fractions = write_temp("fractions.csv",
                                    "fraction_mesh,d_min_mm,d_max_mm,apparent_density_g_cm3\n"
                                    "-4+8,2.38,4.76,1.377\n-8+14,2.5,2.38,1.5\n");
  msg = error_of([&] { read_size_fractions(fractions); });
  EXPECT_NE(msg.find(":3: column 3 (d_max_mm)"), std::string::npos) << msg;

  const auto psd = write_temp("psd.csv",
                              "fraction_mesh,d_lo_mm,d_hi_mm,percent\n-4+6,1,2,50\n-4+6,2,3,40\n");
  msg = error_of([&] { read_within_fraction_distributions(psd); });
  EXPECT_NE(msg.find("sum to 90"), std::string::npos) << msg;
}

TEST(UnitRecipe, FractionWithoutDensityOrUnknownIsAnInputError) {
  auto catalogue = read_grain_catalogue(reference_directory());
  PopulationOptions o;
  std::string msg = error_of([&] { generate_population(mono_fraction_recipe("-100+200"), catalogue, o); });
  EXPECT_NE(msg.find("apparent density is not given"), std::string::npos) << msg;
  msg = error_of([&] { generate_population(mono_fraction_recipe("-3+5"), catalogue, o); });
  EXPECT_NE(msg.find("unknown size fraction '-3+5'"), std::string::npos) << msg;
  o.sample_mass = -1;
  EXPECT_THROW(generate_population(mono_fraction_recipe("-4+8"), catalogue, o), InputError);
}

}  // namespace
}  // namespace dem
