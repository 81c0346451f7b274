#include "coupling/constriction.h"

#include <cmath>

#include "dem/core/error.h"

namespace coupling {

namespace {
void require_positive(double value, const char* name, const char* unit) {
  if (!(value > 0) || !std::isfinite(value))
    throw dem::InputError(dem::cat("holm_constriction_conductance: ", name, " = ", value, " ",
                                   unit, " must be finite and > 0"));
}
}  // namespace

double holm_constriction_conductance(double contact_radius, double resistivity_1,
                                     double resistivity_2) {
  require_positive(contact_radius, "contact_radius", "m");
  require_positive(resistivity_1, "resistivity_1", "Ohm m");
  require_positive(resistivity_2, "resistivity_2", "Ohm m");
  // R_c = rho_1/(4a) + rho_2/(4a)  (Holm 1967, eq. 4.05, one half-space per grain).
  constexpr double four = 4.0;
  return four * contact_radius / (resistivity_1 + resistivity_2);
}

double holm_constriction_conductance(double contact_radius, double resistivity) {
  return holm_constriction_conductance(contact_radius, resistivity, resistivity);
}

}  // namespace coupling
