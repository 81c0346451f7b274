#pragma once
// Conductivity of a stack of homogeneous layers along z (e.g. a two-layer series slab, or a bed
// with a denser bottom): the analytic effective conductivity of such a stack in series is the
// thickness-weighted harmonic mean, which makes it the standard verification case.
#include <deal.II/base/function.h>
#include <deal.II/base/point.h>

#include <vector>

namespace fem::conduction {

/// sigma(z) piecewise constant in layers stacked along z: layer l covers
/// [interfaces[l-1], interfaces[l]) with interfaces[-1] = -inf and interfaces[n-1] = +inf,
/// i.e. `interfaces` holds the n-1 interior interface heights [m], increasing.
class LayeredConductivity : public dealii::Function<3> {
 public:
  /// @param interfaces    n-1 increasing interface heights z [m]
  /// @param conductivity  n layer conductivities [S/m], all > 0
  LayeredConductivity(std::vector<double> interfaces, std::vector<double> conductivity);
  double value(const dealii::Point<3>& p, const unsigned int component = 0) const override;

 private:
  std::vector<double> interfaces_;
  std::vector<double> conductivity_;
};

/// Effective conductivity of layers in series between electrodes at z = 0 and z = Lz:
/// sigma_eff = Lz / sum_l (t_l / sigma_l), t_l the layer thicknesses (harmonic mean).
/// @param interfaces   n-1 increasing interface heights, inside (0, Lz) [m]
/// @param conductivity n layer conductivities [S/m]
/// @param height       Lz [m]
/// @return sigma_eff [S/m]
double series_effective_conductivity(const std::vector<double>& interfaces,
                                     const std::vector<double>& conductivity, double height);

}  // namespace fem::conduction
