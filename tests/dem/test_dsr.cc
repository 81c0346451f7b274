// DSR in silico (thesis sections 7.6-7.7): an hcp pitch disc (371 spheres, R = 0.08 mm,
// 2 mm x 0.41 mm) between plates, upper plate oscillating in rotation. The lattice factor
// alpha = |G*|_DEM / |G*|_Burgers is calibrated at one frequency (20 Hz), as the thesis
// calibrates its plate stiffness at 60 Hz; then |G*| and delta at other frequencies, with and
// without frequency amplification, must match the analytic model of pitch at 150 C
// (table 8.4) within 5 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dem/core/error.h"
#include "dem/scenes/dsr.h"
#include "models/burgers.h"

namespace dem {
namespace {

TEST(UnitDsr, SinusoidFitRecoversAmplitudeAndPhaseDespiteDrift) {
  std::vector<real> t, y;
  const real omega = 2 * pi * 3;
  for (int k = 0; k < 400; ++k) {
    t.push_back(1 + k / 400.0 / 3);
    y.push_back(2.5 * std::sin(omega * t.back() + 0.7) + 0.3 - 0.8 * t.back());
  }
  real residual = 1;
  const auto [amplitude, phase] = fit_sinusoid(t, y, omega, &residual);
  EXPECT_NEAR(amplitude, 2.5, 1e-10);
  EXPECT_NEAR(phase, 0.7, 1e-10);
  EXPECT_LT(residual, 1e-10);
}

// The verification disc: 2 mm x 0.5 mm of pitch with the same Burger's set normal and tangential.
DsrSample pitch_disc(const models::BurgersParameters& p) {
  DsrSample sample;
  sample.diameter = 2e-3;
  sample.height = 0.5e-3;
  sample.pitch.normal = {p.maxwell_stiffness, p.maxwell_viscosity, p.kelvin_stiffness, p.kelvin_viscosity};
  sample.pitch.tangential = sample.pitch.normal;
  return sample;
}

TEST(VerificationDsr, PitchDiscFollowsTheBurgersModelAcrossTheSweep) {
  const models::BurgersParameters pitch{1231, 721, 24.8, 11.85};  // pitch 150 C, table 8.4
  const DsrSample sample = pitch_disc(pitch);
  auto run = [&](real f, real xi) {
    DsrTest test;
    test.frequency = f;
    test.amplification = xi;
    test.time_step_fraction = 0.2;
    const DsrResult r = run_dsr(sample, test);
    const auto a = models::dynamic_response(pitch, 2 * pi * f);
    std::printf("DSR f = %g Hz, xi = %g: %zu spheres, %zu steps of %.3g s: |G*| = %.5g Pa (analytic %.5g), "
                "delta = %.3f deg (analytic %.3f)\n",
                f, xi, r.n_spheres, r.steps, r.time_step, r.complex_modulus, a.complex_modulus,
                r.phase_angle * 180 / pi, a.phase_angle * 180 / pi);
    return std::pair<DsrResult, models::DynamicResponse>{r, a};
  };
  const auto [calibration, analytic20] = run(20, 1);
  const real alpha = calibration.complex_modulus / analytic20.complex_modulus;
  EXPECT_GT(alpha, 0.3);
  EXPECT_LT(alpha, 1.5);
  EXPECT_NEAR(calibration.phase_angle / analytic20.phase_angle, 1, 0.05);
  for (const auto& [f, xi] : {std::pair<real, real>{60, 1}, {2, 10}}) {
    const auto [r, a] = run(f, xi);
    EXPECT_NEAR(r.complex_modulus / (alpha * a.complex_modulus), 1, 0.05) << f << " Hz, xi " << xi;
    EXPECT_NEAR(r.phase_angle / a.phase_angle, 1, 0.05) << f << " Hz, xi " << xi;
    EXPECT_NEAR(r.strain_amplitude, 0.01, 1e-3);
  }
}

// A small normal preload (5 Pa, 0.4 % of Km; the upper plate a PI servo on it, pressing one
// period before the oscillation and holding it through the test): the mean normal stress over
// the fit window is the target, and |G*| and delta stay within 5 % of the analytic model with
// alpha calibrated without preload (the Burger's contacts are linear, so the normal load adds
// no shear stiffness; only the gap shrinks by the creep, which eq 7.9 takes as the mean gap).
TEST(VerificationDsr, SmallNormalPreloadIsHeldAndLeavesGStarAndDelta) {
  const models::BurgersParameters pitch{1231, 721, 24.8, 11.85};  // pitch 150 C, table 8.4
  const DsrSample sample = pitch_disc(pitch);
  DsrTest test;
  test.frequency = 20;
  test.time_step_fraction = 0.2;
  const DsrResult free = run_dsr(sample, test);
  EXPECT_NEAR(free.normal_stress_mean, 0, 0.05);  // cohesive lattice at rest: no normal load
  EXPECT_EQ(free.test_gap, free.gap);
  const real alpha = free.complex_modulus / models::dynamic_response(pitch, 2 * pi * 20).complex_modulus;
  test.normal_preload = 5;
  test.preload_cycles = 2;
  for (const auto& [f, xi] : {std::pair<real, real>{20, 1}, {2, 10}}) {
    test.frequency = f;
    test.amplification = xi;
    const DsrResult r = run_dsr(sample, test);
    const auto a = models::dynamic_response(pitch, 2 * pi * f);
    std::printf("DSR preload 5 Pa, f = %g Hz, xi = %g: normal stress %.4g +- %.3g Pa, gap %.5g -> %.5g mm, "
                "|G*| = %.5g Pa (alpha x analytic %.5g), delta = %.3f deg (analytic %.3f)\n",
                f, xi, r.normal_stress_mean, r.normal_stress_rms, 1e3 * r.gap, 1e3 * r.test_gap, r.complex_modulus,
                alpha * a.complex_modulus, r.phase_angle * 180 / pi, a.phase_angle * 180 / pi);
    EXPECT_NEAR(r.normal_stress_mean / 5, 1, 0.05) << f << " Hz";
    EXPECT_LT(r.test_gap, r.gap);  // pressed
    EXPECT_NEAR(r.complex_modulus / (alpha * a.complex_modulus), 1, 0.05) << f << " Hz";
    EXPECT_NEAR(r.phase_angle / a.phase_angle, 1, 0.05) << f << " Hz";
  }
}

TEST(UnitDsr, BadParametersAreRefused) {
  DsrSample sample;
  sample.pitch.normal = {1231, 721, 24.8, 11.85};
  sample.pitch.tangential = sample.pitch.normal;
  DsrTest test;
  test.amplification = 0.5;
  EXPECT_THROW(run_dsr(sample, test), InputError);
  test.amplification = 1;
  test.normal_preload = -1;  // a tensile "preload"
  EXPECT_THROW(run_dsr(sample, test), InputError);
  sample.height = 0.1e-3;
  EXPECT_THROW(run_dsr(sample, DsrTest{}), InputError);
}

}  // namespace
}  // namespace dem
