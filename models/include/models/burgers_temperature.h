#pragma once
// Temperature dependence of Burger's parameters: an Arrhenius law per element,
//   P(T) = P(T_ref) exp[(E_P / R) (1/T - 1/T_ref)],   T in kelvin,
// fitted by linear least squares of ln P on 1/T over parameter sets measured at several
// temperatures (thesis table 8.4: pitch at 135, 140, 145, 150 C). A positive E_P means the
// element softens (springs) or thins (dashpots) with temperature. With one activation energy
// shared by Cm and Ck this is the classical time-temperature shift of the dashpots; here each
// element gets its own so that the misfit of each is visible (docs/validation/rheology.md).
#include <array>
#include <vector>

#include "models/burgers.h"

namespace models {

struct BurgersAtTemperature {
  double temperature_C = 0;      ///< [C]
  BurgersParameters parameters;  ///< [Pa, Pa.s]
};

struct ArrheniusBurgers {
  double reference_temperature_C = 0;
  BurgersParameters at_reference;                ///< P(T_ref) from the fit [Pa, Pa.s]
  std::array<double, 4> activation_energy{};     ///< E for Km, Cm, Kk, Ck [J/mol]
  std::array<double, 4> rms_log_residual{};      ///< rms of ln(P_fit / P_data) over the sets [-]
  /// Parameters at temperature T [C].
  BurgersParameters at(double temperature_C) const;
};

/// Fits the Arrhenius law to `sets` (at least two distinct temperatures, all parameters > 0;
/// dem::InputError otherwise). T_ref is the reference temperature of the result [C].
ArrheniusBurgers fit_arrhenius(const std::vector<BurgersAtTemperature>& sets, double reference_temperature_C);

}  // namespace models
