#pragma once
// Burger's model parameters as data (materials and material pairs carry them); the contact law
// that uses them is in burgers_model.h, the physics in docs/rheology.md.
#include <limits>

#include "dem/core/types.h"

namespace dem {

/// The four elements of a Burger's body: Maxwell spring Km and dashpot Cm in series with a
/// Kelvin spring Kk parallel to a dashpot Ck (thesis figure 3.3). Units depend on the scale:
/// macroscale (a material) Pa and Pa.s; contact scale N/m and N.s/m (eq 7.14).
struct BurgersElements {
  real maxwell_stiffness = 0;  ///< Km
  real maxwell_viscosity = 0;  ///< Cm
  real kelvin_stiffness = 0;   ///< Kk
  real kelvin_viscosity = 0;   ///< Ck
  bool valid() const {
    return maxwell_stiffness > 0 && maxwell_viscosity > 0 && kelvin_stiffness > 0 && kelvin_viscosity > 0;
  }
};

/// The Burger's side of a material (pitch, binder matrix): macroscale parameters in the normal
/// and the tangential direction (the thesis uses the same values for both, section 7.6) and the
/// cohesive limits of its contacts.
struct BurgersMaterial {
  BurgersElements normal;      ///< [Pa, Pa.s]
  BurgersElements tangential;  ///< [Pa, Pa.s]
  /// Tensile strength sigma_t [Pa]: a contact breaks when its tension exceeds
  /// sigma_t * pi R*^2 (R* the effective radius); a broken contact carries no tension until the
  /// spheres separate. Infinity: bonds break only at separation (zero overlap).
  real tensile_strength = std::numeric_limits<real>::infinity();
  /// Shear cohesion tau_c [Pa]: |F_t| <= mu max(F_n, 0) + tau_c pi R*^2 (the cohesive part only
  /// while the bond is intact). Infinity: no tangential slip.
  real shear_strength = std::numeric_limits<real>::infinity();
};

}  // namespace dem
