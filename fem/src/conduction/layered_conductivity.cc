#include "fem/conduction/layered_conductivity.h"

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>

namespace fem::conduction {

using dealii::ExcMessage;

LayeredConductivity::LayeredConductivity(std::vector<double> interfaces,
                                         std::vector<double> conductivity)
    : interfaces_(std::move(interfaces)), conductivity_(std::move(conductivity)) {
  AssertThrow(!conductivity_.empty(), ExcMessage("LayeredConductivity: no layers given"));
  AssertThrow(interfaces_.size() + 1 == conductivity_.size(),
              ExcMessage("LayeredConductivity: " + std::to_string(conductivity_.size()) +
                         " layers need " + std::to_string(conductivity_.size() - 1) +
                         " interfaces, not " + std::to_string(interfaces_.size())));
  AssertThrow(std::is_sorted(interfaces_.begin(), interfaces_.end()),
              ExcMessage("LayeredConductivity: interface heights must increase"));
  for (std::size_t l = 0; l < conductivity_.size(); ++l)
    AssertThrow(conductivity_[l] > 0 && std::isfinite(conductivity_[l]),
                ExcMessage("LayeredConductivity: conductivity of layer " + std::to_string(l) +
                           " = " + std::to_string(conductivity_[l]) + " S/m must be finite and > 0"));
}

double LayeredConductivity::value(const dealii::Point<3>& p, const unsigned int component) const {
  (void)component;
  AssertIndexRange(component, 1);
  // Number of interfaces at or below z = index of the layer holding z.
  const std::size_t layer =
      std::upper_bound(interfaces_.begin(), interfaces_.end(), p[2]) - interfaces_.begin();
  return conductivity_[layer];
}

double series_effective_conductivity(const std::vector<double>& interfaces,
                                     const std::vector<double>& conductivity, double height) {
  AssertThrow(height > 0, ExcMessage("series_effective_conductivity: height must be > 0"));
  AssertThrow(interfaces.size() + 1 == conductivity.size(),
              ExcMessage("series_effective_conductivity: need one interface fewer than layers"));
  // Resistances of the layers add: Lz / sigma_eff = sum_l t_l / sigma_l.
  double resistance_sum = 0;  // sum_l t_l / sigma_l [m^2 Ohm]
  double bottom = 0;
  for (std::size_t l = 0; l < conductivity.size(); ++l) {
    const double top = l < interfaces.size() ? interfaces[l] : height;
    AssertThrow(top >= bottom && top <= height,
                ExcMessage("series_effective_conductivity: interfaces must increase inside (0, Lz)"));
    resistance_sum += (top - bottom) / conductivity[l];
    bottom = top;
  }
  return height / resistance_sum;
}

}  // namespace fem::conduction
