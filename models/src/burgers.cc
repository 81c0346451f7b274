#include "models/burgers.h"

#include <cmath>

#include "dem/core/error.h"

namespace models {

void BurgersParameters::validate(const char* what) const {
  const struct {
    const char* name;
    double value;
  } entries[] = {{"Km (maxwell_stiffness)", maxwell_stiffness},
                 {"Cm (maxwell_viscosity)", maxwell_viscosity},
                 {"Kk (kelvin_stiffness)", kelvin_stiffness},
                 {"Ck (kelvin_viscosity)", kelvin_viscosity}};
  for (const auto& e : entries)
    if (!std::isfinite(e.value) || e.value <= 0)
      throw dem::InputError(dem::cat(what, ": ", e.name, " = ", e.value, " must be finite and > 0"));
}

BurgersParameters amplified(const BurgersParameters& p, double xi) {
  if (!(xi > 0) || !std::isfinite(xi))
    throw dem::InputError(dem::cat("frequency amplification xi = ", xi, " must be > 0"));
  BurgersParameters a = p;
  a.maxwell_viscosity /= xi;
  a.kelvin_viscosity /= xi;
  return a;
}

BurgersParameters micro_parameters(const BurgersParameters& macro, double element_diameter) {
  if (!(element_diameter > 0))
    throw dem::InputError(dem::cat("element diameter = ", element_diameter, " m must be > 0"));
  // eq 7.14: P_m = L P_M
  return {element_diameter * macro.maxwell_stiffness, element_diameter * macro.maxwell_viscosity,
          element_diameter * macro.kelvin_stiffness, element_diameter * macro.kelvin_viscosity};
}

BurgersParameters contact_parameters(const BurgersParameters& a, const BurgersParameters& b) {
  // eq 7.15: P_contact = 2 P1 P2 / (P1 + P2)
  auto mix = [](double x, double y) { return x + y > 0 ? 2 * x * y / (x + y) : 0.0; };
  return {mix(a.maxwell_stiffness, b.maxwell_stiffness), mix(a.maxwell_viscosity, b.maxwell_viscosity),
          mix(a.kelvin_stiffness, b.kelvin_stiffness), mix(a.kelvin_viscosity, b.kelvin_viscosity)};
}

DynamicResponse dynamic_response(const BurgersParameters& p, double omega) {
  DynamicResponse r;
  r.angular_frequency = omega;
  const double kk = p.kelvin_stiffness, ck = p.kelvin_viscosity;
  const double kelvin = kk * kk + omega * omega * ck * ck;
  r.storage_compliance = 1 / p.maxwell_stiffness + kk / kelvin;                 // eq 8.7
  r.loss_compliance = 1 / (omega * p.maxwell_viscosity) + omega * ck / kelvin;  // eq 8.8
  const double d2 = r.storage_compliance * r.storage_compliance + r.loss_compliance * r.loss_compliance;
  r.storage_modulus = r.storage_compliance / d2;  // G* = 1 / D*, D* = D' - i D''
  r.loss_modulus = r.loss_compliance / d2;
  r.complex_modulus = 1 / std::sqrt(d2);
  r.phase_angle = std::atan2(r.loss_compliance, r.storage_compliance);
  return r;
}

std::complex<double> complex_modulus(const BurgersParameters& p, double omega) {
  const DynamicResponse r = dynamic_response(p, omega);
  return {r.storage_modulus, r.loss_modulus};
}

double creep_compliance(const BurgersParameters& p, double t) {
  if (t < 0) return 0;
  return 1 / p.maxwell_stiffness + t / p.maxwell_viscosity +
         -std::expm1(-t / p.retardation_time()) / p.kelvin_stiffness;
}

double creep_recovery(const BurgersParameters& p, double force, double unload_time, double t) {
  return force * (creep_compliance(p, t) - creep_compliance(p, t - unload_time));
}

double relaxation_modulus(const BurgersParameters& p, double t) {
  if (t < 0) return 0;
  const double km = p.maxwell_stiffness, cm = p.maxwell_viscosity;
  const double kk = p.kelvin_stiffness, ck = p.kelvin_viscosity;
  const double p1 = cm / km + cm / kk + ck / kk, p2 = cm * ck / (km * kk);
  const double q1 = cm, q2 = cm * ck / kk;
  const double root = std::sqrt(p1 * p1 - 4 * p2);
  // r1 = (p1 - root) / (2 p2), written without cancellation: r1 r2 = 1 / p2.
  const double r2 = (p1 + root) / (2 * p2);
  const double r1 = 1 / (p2 * r2);
  return ((q1 - q2 * r1) * std::exp(-r1 * t) - (q1 - q2 * r2) * std::exp(-r2 * t)) / root;
}

}  // namespace models
