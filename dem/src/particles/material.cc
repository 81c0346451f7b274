#include "dem/particles/material.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "dem/core/error.h"

namespace dem {

namespace {
void check_range(const std::string& material, const char* name, real value, real lo, real hi,
                 bool lo_open = false) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok)
    throw InputError(cat("material '", material, "': ", name, " = ", value, " must be in ",
                         lo_open ? "(" : "[", lo, ", ", hi, "]"));
}
constexpr real big = std::numeric_limits<real>::max();

real series(real a, real b) { return a * b / (a + b); }

// Eq 7.15 applied to macro values of two Burger's materials: 2 PA PB / (PA + PB).
BurgersElements harmonic(const BurgersElements& a, const BurgersElements& b) {
  auto h = [](real x, real y) { return 2 * x * y / (x + y); };
  return {h(a.maxwell_stiffness, b.maxwell_stiffness), h(a.maxwell_viscosity, b.maxwell_viscosity),
          h(a.kelvin_stiffness, b.kelvin_stiffness), h(a.kelvin_viscosity, b.kelvin_viscosity)};
}

void set_burgers(PairParameters& p, const BurgersMaterial& m) {
  p.normal_model = NormalModel::burgers;
  p.burgers_normal = m.normal;
  p.burgers_tangential = m.tangential;
  p.tensile_strength = m.tensile_strength;
  p.shear_strength = m.shear_strength;
}
}  // namespace

void Material::validate() const {
  check_range(name, "density", density, 0, big, true);
  check_range(name, "normal_stiffness", normal_stiffness, 0, big, true);
  check_range(name, "tangential_stiffness", tangential_stiffness, 0, big);
  check_range(name, "youngs_modulus", youngs_modulus, 0, big, true);
  check_range(name, "poisson_ratio", poisson_ratio, -1, 0.5);
  check_range(name, "friction", friction, 0, 10);
  check_range(name, "restitution", restitution, 0, 1, true);
  check_range(name, "rolling_friction", rolling_friction, 0, 10);
  check_range(name, "rolling_damping_ratio", rolling_damping_ratio, 0, 10);
  check_range(name, "tangential_damping_ratio", tangential_damping_ratio, 0, 10);
  if (burgers) {
    const std::pair<const char*, const BurgersElements*> directions[] = {{"normal", &burgers->normal},
                                                                          {"tangential", &burgers->tangential}};
    for (const auto& [dir, e] : directions) {
      check_range(name, cat("burgers ", dir, " Km [Pa]").c_str(), e->maxwell_stiffness, 0, big, true);
      check_range(name, cat("burgers ", dir, " Cm [Pa.s]").c_str(), e->maxwell_viscosity, 0, big, true);
      check_range(name, cat("burgers ", dir, " Kk [Pa]").c_str(), e->kelvin_stiffness, 0, big, true);
      check_range(name, cat("burgers ", dir, " Ck [Pa.s]").c_str(), e->kelvin_viscosity, 0, big, true);
    }
    if (!(burgers->tensile_strength > 0))
      throw InputError(cat("material '", name, "': tensile_strength = ", burgers->tensile_strength, " Pa must be > 0"));
    if (!(burgers->shear_strength >= 0))
      throw InputError(cat("material '", name, "': shear_strength = ", burgers->shear_strength, " Pa must be >= 0"));
  }
}

bool MaterialTable::has_pairwise_models() const {
  for (const auto& p : pairs_)
    if (p.normal_model != NormalModel::pair_default) return true;
  return false;
}

bool MaterialTable::uses_model(NormalModel model, NormalModel default_model) const {
  for (const auto& p : pairs_)
    if ((p.normal_model == NormalModel::pair_default ? default_model : p.normal_model) == model) return true;
  return false;
}

bool MaterialTable::all_pairs_use(NormalModel model, NormalModel default_model) const {
  for (const auto& p : pairs_)
    if ((p.normal_model == NormalModel::pair_default ? default_model : p.normal_model) != model) return false;
  return !pairs_.empty();
}

real linear_damping_factor(real e) {
  if (e >= 1) return 0;
  const real l = std::log(e);
  return 2 * (-l) / std::sqrt(pi * pi + l * l);
}

real hertz_damping_factor(real e) {
  if (e >= 1) return 0;
  const real l = std::log(e);
  const real beta = l / std::sqrt(l * l + pi * pi);
  return -2 * std::sqrt(5.0 / 6.0) * beta;
}

std::uint16_t MaterialTable::add(const Material& m) {
  m.validate();
  for (const auto& existing : materials_)
    if (existing.name == m.name) throw InputError(cat("material '", m.name, "' defined twice"));
  materials_.push_back(m);
  pairs_.clear();
  return std::uint16_t(materials_.size() - 1);
}

std::uint16_t MaterialTable::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].name == name) return std::uint16_t(i);
  throw InputError(cat("unknown material '", name, "'"));
}

void MaterialTable::add_override(const PairOverride& o) {
  overrides_.push_back(o);
  pairs_.clear();
}

void MaterialTable::finalize() {
  const std::size_t n = materials_.size();
  if (n == 0) throw InputError("no material defined");
  pairs_.assign(n * n, PairParameters{});
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const Material& A = materials_[a];
      const Material& B = materials_[b];
      PairParameters& p = pairs_[a * n + b];
      p.normal_stiffness = series(A.normal_stiffness, B.normal_stiffness);
      p.tangential_stiffness = (A.tangential_stiffness > 0 && B.tangential_stiffness > 0)
                                   ? series(A.tangential_stiffness, B.tangential_stiffness)
                                   : 0.0;
      p.effective_modulus = 1.0 / ((1 - A.poisson_ratio * A.poisson_ratio) / A.youngs_modulus +
                                   (1 - B.poisson_ratio * B.poisson_ratio) / B.youngs_modulus);
      p.effective_shear_modulus = 1.0 / ((2 - A.poisson_ratio) / A.shear_modulus() +
                                         (2 - B.poisson_ratio) / B.shear_modulus());
      // Mixing rule for the dimensionless coefficients: arithmetic mean, unless overridden.
      p.friction = 0.5 * (A.friction + B.friction);
      p.restitution = 0.5 * (A.restitution + B.restitution);
      p.rolling_friction = 0.5 * (A.rolling_friction + B.rolling_friction);
      p.rolling_damping_ratio = 0.5 * (A.rolling_damping_ratio + B.rolling_damping_ratio);
      p.tangential_damping_ratio = 0.5 * (A.tangential_damping_ratio + B.tangential_damping_ratio);
      // Burger's pairs (thesis fig. 8.1): pitch-pitch and coke-pitch viscoelastic, coke-coke elastic.
      if (A.burgers && B.burgers) {
        set_burgers(p, *A.burgers);
        p.burgers_normal = harmonic(A.burgers->normal, B.burgers->normal);
        p.burgers_tangential = harmonic(A.burgers->tangential, B.burgers->tangential);
        p.tensile_strength = std::min(A.burgers->tensile_strength, B.burgers->tensile_strength);
        p.shear_strength = std::min(A.burgers->shear_strength, B.burgers->shear_strength);
      } else if (A.burgers || B.burgers) {
        set_burgers(p, A.burgers ? *A.burgers : *B.burgers);
      }
    }
  for (const auto& o : overrides_) {
    const auto a = index_of(o.material_a), b = index_of(o.material_b);
    for (auto* p : {&pairs_[a * n + b], &pairs_[b * n + a]}) {
      if (o.friction) p->friction = *o.friction;
      if (o.restitution) p->restitution = *o.restitution;
      if (o.rolling_friction) p->rolling_friction = *o.rolling_friction;
      if (o.normal_stiffness) p->normal_stiffness = *o.normal_stiffness;
      if (o.tangential_stiffness) p->tangential_stiffness = *o.tangential_stiffness;
      if (o.normal_model) p->normal_model = *o.normal_model;
      if (o.burgers) set_burgers(*p, *o.burgers);
    }
    if (o.normal_model == NormalModel::burgers && !pairs_[a * n + b].burgers_normal.valid())
      throw InputError(cat("pair ", o.material_a, "-", o.material_b, ": normal model burgers needs Burger's "
                           "parameters on one of the materials or in the override"));
    if (o.friction && (*o.friction < 0 || *o.friction > 10))
      throw InputError(cat("pair ", o.material_a, "-", o.material_b, ": friction = ", *o.friction,
                           " must be in [0, 10]"));
    if (o.restitution && (*o.restitution <= 0 || *o.restitution > 1))
      throw InputError(cat("pair ", o.material_a, "-", o.material_b,
                           ": restitution = ", *o.restitution, " must be in (0, 1]"));
  }
  for (auto& p : pairs_) {
    p.linear_damping = linear_damping_factor(p.restitution);
    p.hertz_damping = hertz_damping_factor(p.restitution);
  }
}

}  // namespace dem
