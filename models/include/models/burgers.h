#pragma once
// The four-element Burger's model: a Maxwell element (spring Km, dashpot Cm in series) in
// series with a Kelvin element (spring Kk, dashpot Ck in parallel). Thesis section 3.3
// (creep/relaxation, eqs 3.13-3.17) and section 8.6.2 (complex compliance, eqs 8.7-8.8).
//
// The same formulas hold on two scales (the arithmetic does not care):
//  - macroscale (a material): K in Pa, C in Pa.s; the response is a stress [Pa] for a
//    strain [-] and the "force" arguments below are stresses;
//  - contact scale (a DEM contact, eq 7.14 P_micro = L * P_macro): K in N/m, C in N.s/m;
//    the response is a force [N] for a displacement [m].
//
// Governing equation (eq 3.17 / 8.1):
//   f + p1 f' + p2 f'' = q1 u' + q2 u'',
//   p1 = Cm/Km + Cm/Kk + Ck/Kk,  p2 = Cm Ck / (Km Kk),  q1 = Cm,  q2 = Cm Ck / Kk.
//
// Everything here is a pure function of a BurgersParameters value (style G2).
#include <complex>

namespace models {

/// The four Burger's parameters. Named, never coeffs[k] (style G4).
struct BurgersParameters {
  double maxwell_stiffness = 0;  ///< Km [Pa] (macro) or [N/m] (contact)
  double maxwell_viscosity = 0;  ///< Cm [Pa.s] (macro) or [N.s/m] (contact)
  double kelvin_stiffness = 0;   ///< Kk [Pa] or [N/m]
  double kelvin_viscosity = 0;   ///< Ck [Pa.s] or [N.s/m]

  /// Throws dem::InputError naming the parameter unless all four are finite and > 0.
  /// @param what  prefix for the message, e.g. "burgers_parameters.csv:5"
  void validate(const char* what = "Burger's parameters") const;
  /// Kelvin retardation time Ck/Kk [s].
  double retardation_time() const { return kelvin_viscosity / kelvin_stiffness; }
  /// Maxwell relaxation time Cm/Km [s].
  double maxwell_time() const { return maxwell_viscosity / maxwell_stiffness; }
};

/// Frequency amplification of Liu et al. (thesis section 7.6): both dashpot viscosities
/// divided by xi, so that the response at angular frequency xi*omega with the amplified
/// parameters equals the response at omega with the original ones:
///   G*(xi omega; amplified(P, xi)) = G*(omega; P).
/// @param xi  amplification factor (> 0; the thesis uses 1000)
BurgersParameters amplified(const BurgersParameters& p, double xi);

/// Macro -> contact parameter (eq 7.14): P_micro = L * P_macro, L the element diameter [m].
BurgersParameters micro_parameters(const BurgersParameters& macro, double element_diameter);
/// Contact value of two elements' parameters (eq 7.15): 2 P1 P2 / (P1 + P2), per parameter.
BurgersParameters contact_parameters(const BurgersParameters& a, const BurgersParameters& b);

/// Storage/loss compliance and moduli at one angular frequency.
struct DynamicResponse {
  double angular_frequency = 0;  ///< omega [rad/s]
  double storage_compliance = 0; ///< D' [1/Pa], eq 8.7
  double loss_compliance = 0;    ///< D'' [1/Pa], eq 8.8
  double storage_modulus = 0;    ///< G' = D' / |D*|^2 [Pa]
  double loss_modulus = 0;       ///< G'' = D'' / |D*|^2 [Pa]
  double complex_modulus = 0;    ///< |G*| = 1 / |D*| [Pa]
  double phase_angle = 0;        ///< delta = atan(G''/G') = atan(D''/D') [rad], in (0, pi/2)
};

/// Complex compliance D* = D' - i D'' (eqs 8.7, 8.8) and its inverse G* = G' + i G''.
/// @param omega  angular frequency [rad/s], > 0 (omega = 2 pi f)
DynamicResponse dynamic_response(const BurgersParameters& p, double omega);

/// G* = G' + i G'' [Pa] at angular frequency omega [rad/s].
std::complex<double> complex_modulus(const BurgersParameters& p, double omega);

/// Creep compliance J(t) [1/Pa]: the displacement per unit force of a step force applied at
/// t = 0 (zero for t < 0):  J(t) = 1/Km + t/Cm + (1 - exp(-t Kk/Ck)) / Kk.
double creep_compliance(const BurgersParameters& p, double t);

/// Displacement [m] (or strain) under a force step `force` applied at t = 0 and removed at
/// t = unload_time (creep, then recovery), by superposition: F (J(t) - J(t - t1)).
/// After unloading the Maxwell dashpot's flow F t1 / Cm stays as permanent set.
double creep_recovery(const BurgersParameters& p, double force, double unload_time, double t);

/// Relaxation modulus G(t) [Pa]: the force per unit displacement after a displacement step
/// at t = 0. With r1, r2 = (p1 -/+ sqrt(p1^2 - 4 p2)) / (2 p2) (both real and positive, since
/// p1^2 - 4 p2 = (Cm/Km - Ck/Kk)^2 + (Cm/Kk)^2 + 2 (Cm/Kk)(Cm/Km + Ck/Kk) > 0):
///   G(t) = [(q1 - q2 r1) exp(-r1 t) - (q1 - q2 r2) exp(-r2 t)] / sqrt(p1^2 - 4 p2),
/// with G(0) = Km and G(infinity) = 0 (a Burger's body is a liquid).
double relaxation_modulus(const BurgersParameters& p, double t);

/// Steady viscosity (zero-shear) of the model: Cm [Pa.s]; the long-time creep slope is 1/Cm.
inline double zero_shear_viscosity(const BurgersParameters& p) { return p.maxwell_viscosity; }

}  // namespace models
