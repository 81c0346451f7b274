#pragma once
// A contact law composed of sub-models by role (style G3): a normal model (linear or Hertz)
// with its dashpot, the Coulomb tangential spring, optional rolling resistance. The
// combination is chosen by name at setup and dispatched statically in the force loop.
#include <string>
#include <vector>

#include "dem/contact/burgers_model.h"
#include "dem/contact/contact_geometry.h"
#include "dem/contact/normal_model_kind.h"
#include "dem/contact/normal_models.h"
#include "dem/contact/rolling_model.h"
#include "dem/contact/tangential_model.h"

namespace dem {

/// `rolling_spring` selects the elastic-plastic rolling spring instead of the constant torque
/// (with `with_rolling` only); its moment follows the tangential spring in the history.
template <class Normal, bool with_rolling, bool rolling_spring = false>
struct ContactLaw {
  static_assert(with_rolling || !rolling_spring, "the rolling spring is a rolling-resistance model");
  static constexpr std::size_t history_size =
      CoulombTangential::history_size + (rolling_spring ? ElasticPlasticRollingSpring::history_size : 0);

  /// Evaluates the contact; `history` holds history_size doubles owned by this contact.
  [[gnu::always_inline]] ContactForce operator()(const ContactGeometry& g,
                                                 const ContactKinematics& k,
                                                 const PairParameters& p, real* history) const {
    return evaluate(g, k, p, history);
  }
  [[gnu::always_inline]] static inline ContactForce evaluate(const ContactGeometry& g, const ContactKinematics& k,
                               const PairParameters& p, real* history) {
    ContactForce out;
    const real normal_velocity = k.relative_velocity.dot(g.normal);
    typename Normal::Stiffness s;
    const real fn = Normal::force(g, normal_velocity, p, s);
    const Vec3 tangential_velocity = k.relative_velocity - normal_velocity * g.normal;
    const Vec3 ft = CoulombTangential::force(g.normal, tangential_velocity, s.elastic_force,
                                             s.tangential_stiffness, s.tangential_damping,
                                             p.friction, k.dt, history);
    out.normal_force = fn;
    out.force = fn * g.normal + ft;
    if constexpr (rolling_spring)
      out.rolling_torque = ElasticPlasticRollingSpring::torque(g, k, s.elastic_force, s.tangential_stiffness,
                                                               p.rolling_friction, p.rolling_damping_ratio,
                                                               history + CoulombTangential::history_size);
    else if constexpr (with_rolling)
      out.rolling_torque = ConstantRollingTorque::torque(g, k, s.elastic_force, p.rolling_friction);
    return out;
  }
};

/// The simulation-wide choice: the default normal model (a material pair may override it, see
/// PairOverride::normal_model) and whether rolling resistance is evaluated.
struct ContactModelChoice {
  NormalModel normal = NormalModel::linear;
  bool rolling = false;
  RollingModel rolling_model = RollingModel::constant_torque;  ///< which, if `rolling`
  /// True if the contacts carry the elastic-plastic rolling spring.
  bool rolling_spring() const { return rolling && rolling_model == RollingModel::elastic_plastic_spring; }
  /// History stride of the elastic laws (Coulomb spring, and the rolling spring if chosen).
  std::size_t history_size() const {
    return CoulombTangential::history_size + (rolling_spring() ? ElasticPlasticRollingSpring::history_size : 0);
  }
  /// History stride of the law dispatched for `materials`: the largest of the laws in use
  /// (Burger's contacts need 9 doubles, elastic ones 3, or 6 with the rolling spring; mixed
  /// pairs share the stride 9).
  /// Throws InputError if a Burger's pair (or a Burger's default) lacks parameters, or if
  /// Burger's contacts are combined with the rolling spring (not implemented for them).
  std::size_t history_size(const MaterialTable& materials) const;
  /// True if some contact pair uses the Burger's law.
  bool uses_burgers(const MaterialTable& materials) const {
    return materials.uses_model(NormalModel::burgers, normal);
  }
  /// "linear", "hertz" or "burgers"; throws InputError listing the valid names otherwise.
  static NormalModel parse_normal(const std::string& name);
  static std::vector<std::string> normal_names() { return {"linear", "hertz", "burgers"}; }
  /// "constant_torque" (type A) or "epsd" (the elastic-plastic spring); throws InputError otherwise.
  static RollingModel parse_rolling(const std::string& name);
  /// The names parse_normal and parse_rolling read (for records such as run.json).
  static std::string normal_name(NormalModel m);
  static std::string rolling_name(RollingModel m);
  std::string describe() const;
};

/// Critical time step of the Burger's contacts: the instantaneous (Maxwell) spring of the
/// stiffest contact, k = 4 R* Km with R* <= the largest radius (a wall contact), acting on
/// half the smallest contact mass: dt = 2 sqrt(m / (2 k)) [s].
real burgers_critical_time_step(const MaterialTable& materials, NormalModel default_model, real largest_radius,
                                real smallest_mass);

/// Evaluates whichever normal model each material pair selected (the pair's own, or the
/// default): one predictable branch per contact, used only when pairs differ.
/// With `with_burgers`, Burger's pairs are evaluated too and the stride is the Burger's one.
template <bool with_rolling, bool with_burgers = false, bool rolling_spring = false>
struct PairwiseContactLaw {
  static_assert(!(with_burgers && rolling_spring), "Burger's contacts have no rolling spring");
  static constexpr std::size_t history_size =
      with_burgers ? BurgersContactLaw<with_rolling>::history_size
                   : ContactLaw<LinearSpringDashpot, with_rolling, rolling_spring>::history_size;
  NormalModel default_model;
  ContactForce operator()(const ContactGeometry& g, const ContactKinematics& k,
                          const PairParameters& p, real* history) const {
    const NormalModel m = p.normal_model == NormalModel::pair_default ? default_model : p.normal_model;
    if constexpr (with_burgers)
      if (m == NormalModel::burgers) return BurgersContactLaw<with_rolling>::evaluate(g, k, p, history);
    if (m == NormalModel::hertz)
      return ContactLaw<HertzMindlin, with_rolling, rolling_spring>::evaluate(g, k, p, history);
    return ContactLaw<LinearSpringDashpot, with_rolling, rolling_spring>::evaluate(g, k, p, history);
  }
};

}  // namespace dem
