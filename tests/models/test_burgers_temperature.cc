// Arrhenius temperature law of Burger's parameters: exact recovery of a synthetic law, refusal
// of a single temperature.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/core/error.h"
#include "models/burgers_temperature.h"

namespace {

TEST(UnitBurgersTemperature, RecoversASyntheticArrheniusLaw) {
  models::ArrheniusBurgers truth;
  truth.reference_temperature_C = 150;
  truth.at_reference = {1231, 721, 24.8, 11.85};
  truth.activation_energy = {8e4, 1.5e5, 2e4, 1e5};  // J/mol
  std::vector<models::BurgersAtTemperature> sets;
  for (double t : {135.0, 140.0, 145.0, 150.0}) sets.push_back({t, truth.at(t)});
  const auto fit = models::fit_arrhenius(sets, 140);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(fit.activation_energy[k] / truth.activation_energy[k], 1, 1e-9);
    EXPECT_LT(fit.rms_log_residual[k], 1e-12);
  }
  EXPECT_NEAR(fit.at(150).maxwell_viscosity / 721, 1, 1e-9);
  // Cm at 135 C: 721 exp(E/R (1/408.15 - 1/423.15)) for E = 1.5e5 J/mol.
  EXPECT_NEAR(fit.at(135).maxwell_viscosity, 721 * std::exp(1.5e5 / 8.314462618 * (1 / 408.15 - 1 / 423.15)),
              1e-6 * 721);
}

TEST(UnitBurgersTemperature, NeedsTwoTemperatures) {
  EXPECT_THROW(models::fit_arrhenius({{150, {1, 1, 1, 1}}, {150, {2, 2, 2, 2}}}, 150), dem::InputError);
  EXPECT_THROW(models::fit_arrhenius({{150, {1, 1, 1, 1}}, {140, {-2, 2, 2, 2}}}, 150), dem::InputError);
}

}  // namespace
