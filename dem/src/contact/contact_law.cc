#include "dem/contact/contact_law.h"

#include "dem/core/error.h"

namespace dem {

NormalModel ContactModelChoice::parse_normal(const std::string& name) {
  if (name == LinearSpringDashpot::name) return NormalModel::linear;
  if (name == HertzMindlin::name) return NormalModel::hertz;
  throw InputError(cat("unknown normal contact model '", name, "': expected linear or hertz"));
}

std::string ContactModelChoice::describe() const {
  return std::string(normal == NormalModel::linear ? "linear spring-dashpot" : "Hertz-Mindlin") +
         " + Coulomb tangential spring" + (rolling ? " + constant rolling torque" : "");
}

}  // namespace dem
