#include "models/burgers_temperature.h"

#include <cmath>
#include <set>

#include "dem/core/error.h"

namespace models {

namespace {
constexpr double gas_constant = 8.314462618;  // R [J/(mol K)]
constexpr double zero_celsius = 273.15;       // [K]

std::array<double, 4> as_array(const BurgersParameters& p) {
  return {p.maxwell_stiffness, p.maxwell_viscosity, p.kelvin_stiffness, p.kelvin_viscosity};
}
BurgersParameters from_array(const std::array<double, 4>& a) { return {a[0], a[1], a[2], a[3]}; }
}  // namespace

BurgersParameters ArrheniusBurgers::at(double temperature_C) const {
  const double x = 1 / (temperature_C + zero_celsius) - 1 / (reference_temperature_C + zero_celsius);
  std::array<double, 4> p = as_array(at_reference);
  for (int k = 0; k < 4; ++k) p[k] *= std::exp(activation_energy[k] / gas_constant * x);
  return from_array(p);
}

ArrheniusBurgers fit_arrhenius(const std::vector<BurgersAtTemperature>& sets, double reference_temperature_C) {
  std::set<double> temperatures;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    sets[k].parameters.validate(dem::cat("Burger's set ", k + 1, " (", sets[k].temperature_C, " C)").c_str());
    if (!(sets[k].temperature_C > -zero_celsius))
      throw dem::InputError(dem::cat("Burger's set ", k + 1, ": temperature ", sets[k].temperature_C, " C is below 0 K"));
    temperatures.insert(sets[k].temperature_C);
  }
  if (temperatures.size() < 2)
    throw dem::InputError(dem::cat("Arrhenius fit: ", temperatures.size(),
                                   " distinct temperature(s); at least 2 are needed"));
  ArrheniusBurgers fit;
  fit.reference_temperature_C = reference_temperature_C;
  const double x_ref = 1 / (reference_temperature_C + zero_celsius);
  std::array<double, 4> at_ref{};
  for (int k = 0; k < 4; ++k) {
    // ln P = a + b x, x = 1/T - 1/T_ref: ordinary least squares.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(sets.size());
    for (const auto& s : sets) {
      const double x = 1 / (s.temperature_C + zero_celsius) - x_ref;
      const double y = std::log(as_array(s.parameters)[k]);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double a = (sy - b * sx) / n;
    at_ref[k] = std::exp(a);
    fit.activation_energy[k] = b * gas_constant;
    double r2 = 0;
    for (const auto& s : sets) {
      const double x = 1 / (s.temperature_C + zero_celsius) - x_ref;
      r2 += std::pow(a + b * x - std::log(as_array(s.parameters)[k]), 2);
    }
    fit.rms_log_residual[k] = std::sqrt(r2 / n);
  }
  fit.at_reference = from_array(at_ref);
  return fit;
}

}  // namespace models
