#include "dem/contact/contact_law.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/core/error.h"

namespace dem {

NormalModel ContactModelChoice::parse_normal(const std::string& name) {
  if (name == LinearSpringDashpot::name) return NormalModel::linear;
  if (name == HertzMindlin::name) return NormalModel::hertz;
  if (name == BurgersContactLaw<false>::name) return NormalModel::burgers;
  throw InputError(cat("unknown normal contact model '", name, "': expected linear, hertz or burgers"));
}

RollingModel ContactModelChoice::parse_rolling(const std::string& name) {
  if (name == ConstantRollingTorque::name) return RollingModel::constant_torque;
  if (name == ElasticPlasticRollingSpring::name) return RollingModel::elastic_plastic_spring;
  throw InputError(cat("unknown rolling resistance model '", name, "': expected constant_torque or epsd"));
}

std::string ContactModelChoice::normal_name(NormalModel m) {
  switch (m) {
    case NormalModel::linear: return LinearSpringDashpot::name;
    case NormalModel::hertz: return HertzMindlin::name;
    case NormalModel::burgers: return BurgersContactLaw<false>::name;
    case NormalModel::pair_default: break;
  }
  return "pair_default";
}

std::string ContactModelChoice::rolling_name(RollingModel m) {
  return m == RollingModel::elastic_plastic_spring ? ElasticPlasticRollingSpring::name : ConstantRollingTorque::name;
}

std::size_t ContactModelChoice::history_size(const MaterialTable& materials) const {
  if (!uses_burgers(materials)) return history_size();
  if (rolling_spring())
    throw InputError("the rolling spring (rolling_model = epsd) is not implemented for Burger's contacts: "
                     "choose rolling_model = constant_torque");
  for (std::size_t a = 0; a < materials.size(); ++a)
    for (std::size_t b = 0; b < materials.size(); ++b) {
      const PairParameters& p = materials.pair(a, b);
      const NormalModel m = p.normal_model == NormalModel::pair_default ? normal : p.normal_model;
      if (m == NormalModel::burgers && !p.burgers_normal.valid())
        throw InputError(cat("contact model burgers for materials '", materials[a].name, "' and '",
                             materials[b].name, "': neither has Burger's parameters (set them on a "
                             "material, e.g. the pitch, or choose linear/hertz)"));
    }
  return BurgersContactLaw<false>::history_size;
}

real burgers_critical_time_step(const MaterialTable& materials, NormalModel default_model, real largest_radius,
                                real smallest_mass) {
  real km = 0;
  for (std::size_t a = 0; a < materials.size(); ++a)
    for (std::size_t b = 0; b < materials.size(); ++b) {
      const PairParameters& p = materials.pair(a, b);
      if ((p.normal_model == NormalModel::pair_default ? default_model : p.normal_model) != NormalModel::burgers)
        continue;
      km = std::max({km, p.burgers_normal.maxwell_stiffness, p.burgers_tangential.maxwell_stiffness});
    }
  if (km <= 0) return std::numeric_limits<real>::infinity();
  return 2 * std::sqrt(0.5 * smallest_mass / (4 * largest_radius * km));
}

std::string ContactModelChoice::describe() const {
  const char* names[] = {"linear spring-dashpot", "Hertz-Mindlin", "pairwise", "Burger's viscoelastic"};
  return std::string(names[int(normal)]) +
         " + Coulomb tangential spring" +
         (rolling_spring() ? " + elastic-plastic rolling spring" : rolling ? " + constant rolling torque" : "");
}

}  // namespace dem
