// Burger's model: analytic limits and identities of the closed forms (Unit*), and recovery of
// known parameters from synthetic sweeps by the Ceres fit (Verification*).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "dem/core/error.h"
#include "models/burgers.h"
#include "models/burgers_fit.h"

namespace {

using models::BurgersParameters;
constexpr double two_pi = 2.0 * M_PI;

// Pitch at 150 C, thesis table 8.4 [Pa, Pa.s].
const BurgersParameters pitch150{1231, 721, 24.8, 11.85};
// The thesis's verification case of section 3.3.
const BurgersParameters verification_case{5.0e7, 2.5e8, 5.0e7, 2.5e8};

TEST(UnitBurgers, ComplexModulusIsTheSeriesOfMaxwellAndKelvin) {
  // Independent derivation: compliances add in series, 1/G* = 1/Km + 1/(i w Cm) + 1/(Kk + i w Ck).
  for (double omega : {0.01, 0.4, 3.0, 40.0, 400.0}) {
    const std::complex<double> i(0, 1);
    const auto& p = pitch150;
    const std::complex<double> g = 1.0 / (1.0 / p.maxwell_stiffness + 1.0 / (i * omega * p.maxwell_viscosity) +
                                          1.0 / (p.kelvin_stiffness + i * omega * p.kelvin_viscosity));
    const auto r = models::dynamic_response(p, omega);
    EXPECT_NEAR(r.storage_modulus / g.real(), 1, 1e-12) << omega;
    EXPECT_NEAR(r.loss_modulus / g.imag(), 1, 1e-12) << omega;
    EXPECT_NEAR(r.complex_modulus / std::abs(g), 1, 1e-12);
    EXPECT_NEAR(r.phase_angle, std::arg(g), 1e-12);
    EXPECT_NEAR(std::tan(r.phase_angle), r.loss_modulus / r.storage_modulus, 1e-9);
  }
}

TEST(UnitBurgers, FrequencyLimits) {
  const auto& p = pitch150;
  // omega -> infinity: the Maxwell spring alone (eq 8.9), elastic.
  const auto high = models::dynamic_response(p, 1e9);
  EXPECT_NEAR(high.complex_modulus / p.maxwell_stiffness, 1, 1e-6);
  EXPECT_LT(high.phase_angle, 1e-5);
  // omega -> 0: the Maxwell dashpot alone, |G*| / omega -> Cm (eq 8.9), viscous.
  const double omega = 1e-9;
  const auto low = models::dynamic_response(p, omega);
  EXPECT_NEAR(low.complex_modulus / omega / p.maxwell_viscosity, 1, 1e-6);
  EXPECT_NEAR(low.phase_angle, M_PI / 2, 1e-6);
  // A rigid Kelvin element leaves a Maxwell fluid: G' = Km (w tau)^2 / (1 + (w tau)^2).
  BurgersParameters maxwell = p;
  maxwell.kelvin_stiffness = 1e30;
  const double tau = p.maxwell_time(), w = 2.0 / tau;
  EXPECT_NEAR(models::dynamic_response(maxwell, w).storage_modulus,
              p.maxwell_stiffness * (w * tau) * (w * tau) / (1 + (w * tau) * (w * tau)), 1e-9 * p.maxwell_stiffness);
}

TEST(UnitBurgers, FrequencyAmplificationShiftsTheCurve) {
  const double xi = 1000;
  const BurgersParameters a = models::amplified(pitch150, xi);
  for (double omega : {0.3, 3.0, 30.0}) {
    const auto r0 = models::dynamic_response(pitch150, omega);
    const auto r1 = models::dynamic_response(a, xi * omega);
    EXPECT_NEAR(r1.complex_modulus / r0.complex_modulus, 1, 1e-12);
    EXPECT_NEAR(r1.phase_angle, r0.phase_angle, 1e-12);
  }
  EXPECT_THROW(models::amplified(pitch150, 0), dem::InputError);
}

TEST(UnitBurgers, MicroParametersAndHarmonicMixing) {
  const auto micro = models::micro_parameters(pitch150, 0.16e-3);  // eq 7.14, L = 2 R = 0.16 mm
  EXPECT_DOUBLE_EQ(micro.maxwell_stiffness, 0.16e-3 * 1231);
  const auto same = models::contact_parameters(micro, micro);  // eq 7.15 of equal elements
  EXPECT_NEAR(same.kelvin_viscosity, micro.kelvin_viscosity, 1e-18);
  const auto mixed = models::contact_parameters({1, 1, 1, 1}, {3, 3, 3, 3});
  EXPECT_DOUBLE_EQ(mixed.maxwell_stiffness, 1.5);
}

TEST(UnitBurgers, CreepComplianceLimits) {
  const auto& p = verification_case;
  EXPECT_DOUBLE_EQ(models::creep_compliance(p, -1), 0);
  EXPECT_NEAR(models::creep_compliance(p, 0) * p.maxwell_stiffness, 1, 1e-14);  // instantaneous spring
  // Long times: J -> 1/Km + 1/Kk + t/Cm.
  const double t = 200 * p.retardation_time();
  EXPECT_NEAR(models::creep_compliance(p, t), 1 / p.maxwell_stiffness + 1 / p.kelvin_stiffness + t / p.maxwell_viscosity,
              1e-12 * models::creep_compliance(p, t));
  // Recovery: the permanent set is the Maxwell dashpot flow F t1 / Cm.
  const double force = 10, t1 = 8;
  EXPECT_NEAR(models::creep_recovery(p, force, t1, t1 + 300 * p.retardation_time()),
              force * t1 / p.maxwell_viscosity, 1e-10);
}

TEST(UnitBurgers, RelaxationModulusSolvesTheGoverningEquation) {
  // G(0) = Km; for t > 0, G + p1 G' + p2 G'' = 0 (eq 3.17 with u' = u'' = 0); G -> 0.
  for (const auto& p : {pitch150, verification_case, BurgersParameters{68126166, 3147473170, 146484979, 32036292}}) {
    EXPECT_NEAR(models::relaxation_modulus(p, 0) / p.maxwell_stiffness, 1, 1e-12);
    const double p1 = p.maxwell_time() + p.maxwell_viscosity / p.kelvin_stiffness + p.retardation_time();
    const double p2 = p.maxwell_viscosity * p.kelvin_viscosity / (p.maxwell_stiffness * p.kelvin_stiffness);
    const double scale = std::min(p.maxwell_time(), p.retardation_time());
    for (double t : {0.3 * scale, scale, 3 * scale}) {
      const double h = 1e-4 * scale;
      const double g = models::relaxation_modulus(p, t);
      const double g1 = (models::relaxation_modulus(p, t + h) - models::relaxation_modulus(p, t - h)) / (2 * h);
      const double g2 = (models::relaxation_modulus(p, t + h) - 2 * g + models::relaxation_modulus(p, t - h)) / (h * h);
      EXPECT_NEAR((g + p1 * g1 + p2 * g2) / std::abs(g), 0, 1e-5) << t;
    }
    EXPECT_LT(models::relaxation_modulus(p, 1e3 * (p1 + p.maxwell_time())), 1e-12 * p.maxwell_stiffness);
  }
}

TEST(UnitBurgers, CreepAndRelaxationAreInterconverted) {
  // Convolution identity of linear viscoelasticity: int_0^t G(t - s) dJ(s) = 1 for t > 0
  // (a step of J(0) at s = 0, then J'(s) ds). Trapezoidal quadrature.
  const auto& p = pitch150;
  const double t = 2.0;
  const int n = 20000;
  const double h = t / n;
  double integral = models::relaxation_modulus(p, t) * models::creep_compliance(p, 0);
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5) * h;
    const double dj = models::creep_compliance(p, s + 0.5 * h) - models::creep_compliance(p, s - 0.5 * h);
    integral += models::relaxation_modulus(p, t - s) * dj;
  }
  EXPECT_NEAR(integral, 1, 1e-4);
}

TEST(UnitBurgersFit, StartingPointIsEq810) {
  const auto sweep = models::synthetic_sweep(pitch150, models::log_spaced(0.06, 60, 16));
  const auto start = models::starting_point(sweep);
  const auto high = models::dynamic_response(pitch150, two_pi * 60);
  const auto low = models::dynamic_response(pitch150, two_pi * 0.06);
  EXPECT_NEAR(start.maxwell_stiffness / high.complex_modulus, 1, 1e-12);
  EXPECT_NEAR(start.maxwell_viscosity / (low.complex_modulus / (two_pi * 0.06)), 1, 1e-12);
}

TEST(UnitBurgersFit, BadSweepsAreRefused) {
  auto sweep = models::synthetic_sweep(pitch150, models::log_spaced(0.06, 60, 16));
  EXPECT_NO_THROW(models::validate_sweep(sweep));
  auto negative = sweep;
  negative[3].storage_modulus = -5;
  EXPECT_THROW(models::fit_burgers(negative), dem::InputError);
  const std::vector<models::SweepPoint> single(4, sweep[5]);  // four repeats of one frequency
  try {
    models::fit_burgers(single);
    FAIL() << "a single frequency must be refused";
  } catch (const dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("distinct frequenc"), std::string::npos) << e.what();
  }
  models::FitOptions starved;
  starved.max_iterations = 1;
  try {
    models::fit_burgers(sweep, starved);
    FAIL() << "one iteration cannot converge";
  } catch (const dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge"), std::string::npos) << e.what();
  }
}

void expect_recovered(const BurgersParameters& truth, double noise, unsigned seed, double tolerance) {
  std::vector<models::SweepPoint> sweep = models::synthetic_sweep(truth, models::log_spaced(0.06, 60, 16));
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  for (auto& pt : sweep) {
    pt.storage_modulus *= 1 + noise * gauss(rng);
    pt.loss_modulus *= 1 + noise * gauss(rng);
  }
  const models::BurgersFit fit = models::fit_burgers(sweep);
  ASSERT_TRUE(fit.identifiable);
  const double t[4] = {truth.maxwell_stiffness, truth.maxwell_viscosity, truth.kelvin_stiffness, truth.kelvin_viscosity};
  const double f[4] = {fit.parameters.maxwell_stiffness, fit.parameters.maxwell_viscosity,
                       fit.parameters.kelvin_stiffness, fit.parameters.kelvin_viscosity};
  const double s[4] = {fit.standard_error.maxwell_stiffness, fit.standard_error.maxwell_viscosity,
                       fit.standard_error.kelvin_stiffness, fit.standard_error.kelvin_viscosity};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(f[k] / t[k], 1, tolerance) << "parameter " << k;
    if (noise > 0) {
      EXPECT_LT(std::abs(f[k] - t[k]), 4 * s[k]) << "parameter " << k << ": error beyond 4 sigma";
      EXPECT_GT(s[k], 0);
    }
  }
  // The rms relative error of the fit matches the noise put in (chi^2 / dof ~ 1).
  if (noise > 0) EXPECT_NEAR(fit.rms_relative_error / noise, 1, 0.45);
}

TEST(VerificationBurgersFit, RecoversExactParametersWithoutNoise) {
  expect_recovered(pitch150, 0, 1, 1e-6);
  expect_recovered(BurgersParameters{3867.136, 37.11, 10.047, 7.375}, 0, 1, 1e-6);  // table 7.1
  expect_recovered(BurgersParameters{68126166, 3147473170, 146484979, 32036292}, 0, 1, 1e-6);  // binder
}

TEST(VerificationBurgersFit, RecoversParametersFromNoisySweeps) {
  for (unsigned seed : {11u, 12u, 13u}) expect_recovered(pitch150, 0.02, seed, 0.15);
}

TEST(VerificationBurgersFit, PoorlyDeterminedParameterIsReportedOrRefused) {
  // Pitch at 140 C (table 8.4): in 0.06-60 Hz the Maxwell dashpot adds only ~3 % to D'' at
  // the lowest frequency, so Cm is weakly determined. With 0.5 % noise the fit is returned
  // and the Jacobian uncertainty of Cm is large while Km, Kk, Ck stay sharp; with 2 % noise
  // (this seed) Cm runs away and the fit is refused, naming Cm.
  const BurgersParameters pitch140{2223, 1547, 8.02, 15.64};
  auto noisy = [&](double noise, unsigned seed) {
    auto sweep = models::synthetic_sweep(pitch140, models::log_spaced(0.06, 60, 16));
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0, 1);
    for (auto& pt : sweep) {
      pt.storage_modulus *= 1 + noise * gauss(rng);
      pt.loss_modulus *= 1 + noise * gauss(rng);
    }
    return sweep;
  };
  const auto fit = models::fit_burgers(noisy(0.005, 5));
  EXPECT_GT(fit.standard_error.maxwell_viscosity / fit.parameters.maxwell_viscosity, 0.1);
  EXPECT_LT(std::abs(fit.parameters.maxwell_viscosity - pitch140.maxwell_viscosity), 4 * fit.standard_error.maxwell_viscosity);
  EXPECT_NEAR(fit.parameters.maxwell_stiffness / pitch140.maxwell_stiffness, 1, 0.02);
  EXPECT_NEAR(fit.parameters.kelvin_stiffness / pitch140.kelvin_stiffness, 1, 0.02);
  EXPECT_NEAR(fit.parameters.kelvin_viscosity / pitch140.kelvin_viscosity, 1, 0.02);
  try {
    models::fit_burgers(noisy(0.02, 5));
    FAIL() << "Cm is not determined by this sweep";
  } catch (const dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Cm"), std::string::npos) << e.what();
  }
}

}  // namespace
