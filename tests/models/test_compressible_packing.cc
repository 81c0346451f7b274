// De Larrard's compressible packing model (models/compressible_packing.h) against its known
// limits: one class returns its own packing density, very different sizes reach the Furnas
// maximum, equal sizes behave as one class, K -> infinity gives the virtual density.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/core/error.h"
#include "models/compressible_packing.h"

namespace models {
namespace {

TEST(UnitCompressiblePacking, InteractionCoefficientsLimits) {
  EXPECT_NEAR(loosening_coefficient(1, 1), 1, 1e-12);
  EXPECT_NEAR(wall_effect_coefficient(1, 1), 1, 1e-12);
  EXPECT_LT(loosening_coefficient(1e-6, 1), 2e-3);
  EXPECT_LT(wall_effect_coefficient(1e-6, 1), 2e-6);
  // Monotone in the size ratio.
  EXPECT_LT(loosening_coefficient(0.2, 1), loosening_coefficient(0.5, 1));
  EXPECT_LT(wall_effect_coefficient(0.2, 1), wall_effect_coefficient(0.5, 1));
  EXPECT_THROW(loosening_coefficient(2, 1), dem::InputError);
}

TEST(VerificationCompressiblePacking, MonoClassReturnsItsOwnPackingDensity) {
  for (const double phi : {0.52, 0.545, 0.60}) {
    for (const double k : {4.1, vibration_compaction_index, 9.0}) {
      const double beta = residual_packing_density(phi, k);
      EXPECT_NEAR(beta, phi * (1 + 1 / k), 1e-15);
      const CompressiblePackingModel m({{"a", 2e-3, beta}});
      EXPECT_NEAR(m.virtual_density({1.0}), beta, 1e-14);
      EXPECT_NEAR(m.packing_density({1.0}, k), phi, 1e-10);
      EXPECT_NEAR(m.compaction_index({1.0}, phi), k, 1e-9);
    }
  }
}

TEST(VerificationCompressiblePacking, VeryDifferentSizesReachTheFurnasLimit) {
  const double b1 = 0.62, b2 = 0.58;
  const CompressiblePackingModel m({{"coarse", 1e-2, b1}, {"fine", 1e-12, b2}});
  // Furnas: fines fill the coarse skeleton's voids, gamma_max = b1 + (1 - b1) b2 at
  // y1 = b1 / gamma_max; the maximum over y1 of gamma(y1) approaches it.
  const double furnas = b1 + (1 - b1) * b2, y_star = b1 / furnas;
  double best = 0, best_y = 0;
  for (int k = 1; k < 2000; ++k) {
    const double y1 = k / 2000.0;
    const double g = m.virtual_density({y1, 1 - y1});
    if (g > best) best = g, best_y = y1;
  }
  EXPECT_NEAR(best, furnas, 2e-3);
  EXPECT_NEAR(best_y, y_star, 2e-3);
  // Each branch: coarse-dominant gamma_1 = b1 / y1, fine-dominant gamma_2 = b2 / (1 - (1 - b2) y1).
  const auto g = m.partial_virtual_densities({0.5, 0.5});
  EXPECT_NEAR(g[0], b1 / 0.5, 1e-3);
  EXPECT_NEAR(g[1], b2 / (1 - (1 - b2) * 0.5), 1e-3);
  // The actual density at vibration stays below the virtual one and tends to it as K grows.
  const double phi = m.packing_density({y_star, 1 - y_star});
  EXPECT_LT(phi, best);
  EXPECT_NEAR(m.packing_density({y_star, 1 - y_star}, 1e7), m.virtual_density({y_star, 1 - y_star}), 1e-5);
}

TEST(VerificationCompressiblePacking, EqualSizesActAsOneClass) {
  // Two classes of one size and one beta: any split gives the mono-class result.
  const double beta = 0.64;
  const CompressiblePackingModel m({{"a", 1e-3, beta}, {"b", 1e-3, beta}});
  for (const double y1 : {0.1, 0.5, 0.9}) {
    EXPECT_NEAR(m.virtual_density({y1, 1 - y1}), beta, 1e-12);
    EXPECT_NEAR(m.packing_density({y1, 1 - y1}), beta / (1 + 1 / vibration_compaction_index), 1e-9);
  }
}

TEST(VerificationCompressiblePacking, BinaryMixtureHasAMaximumBetweenTheMonoDensities) {
  // Sizes 2:1 -> an interior maximum above both mono densities, lower than Furnas'.
  const double b = residual_packing_density(0.55, vibration_compaction_index);
  const CompressiblePackingModel m({{"coarse", 4e-3, b}, {"fine", 2e-3, b}});
  double best = 0;
  for (int k = 1; k < 100; ++k) best = std::max(best, m.packing_density({k / 100.0, 1 - k / 100.0}));
  EXPECT_GT(best, 0.55 + 1e-3);
  EXPECT_LT(best, 0.55 + (1 - 0.55) * 0.55);
}

TEST(UnitCompressiblePacking, BadInputIsAnInputError) {
  EXPECT_THROW(CompressiblePackingModel({}), dem::InputError);
  EXPECT_THROW(CompressiblePackingModel({{"a", 0, 0.6}}), dem::InputError);
  EXPECT_THROW(CompressiblePackingModel({{"a", 1e-3, 1.2}}), dem::InputError);
  const CompressiblePackingModel m({{"a", 1e-3, 0.6}, {"b", 1e-4, 0.6}});
  EXPECT_THROW(m.virtual_density({0.5, 0.6}), dem::InputError);
  EXPECT_THROW(m.virtual_density({1.0}), dem::InputError);
  EXPECT_THROW(residual_packing_density(0.9, 4.75), dem::InputError);  // beta > 1
  const auto y = volume_fractions({0.5, 0.5}, {1377, 1532});
  EXPECT_NEAR(y[0], (0.5 / 1377) / (0.5 / 1377 + 0.5 / 1532), 1e-15);
  EXPECT_THROW(volume_fractions({0.5}, {0}), dem::InputError);
}

}  // namespace
}  // namespace models
