#include "models/loop/family.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

#include "dem/core/error.h"

namespace models::loop {

namespace {

constexpr double gas_constant = 8.314462618;  // J/(mol K)
constexpr double two_pi = 2.0 * M_PI;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

ParameterSpec positive(const char* name, double value, double to_si, const char* description) {
  ParameterSpec p;
  p.name = name;
  p.default_value = value;
  p.positive = true;
  p.to_si = to_si;
  p.description = description;
  return p;
}
ParameterSpec signed_param(const char* name, double value, double scale, double to_si, const char* description,
                           double offset = 0) {
  ParameterSpec p;
  p.name = name;
  p.default_value = value;
  p.positive = false;
  p.scale = scale;
  p.to_si = to_si;
  p.si_offset = offset;
  p.description = description;
  return p;
}

const ActiveEffect* find_effect(const std::vector<ActiveEffect>& effects, const char* id) {
  for (const auto& e : effects)
    if (e.id == id) return &e;
  return nullptr;
}

double si(const ParameterSpec& p, double v) { return p.to_si * v + p.si_offset; }

// ------------------------------------------------------------------------------------------
// Rheology: Burger's model.
class Rheology : public FamilyModel {
 public:
  enum { km, cm, kk, ck, t_ref, rho_coke, rho_pitch, n_base };
  Family family() const override { return Family::rheology; }
  std::vector<ParameterSpec> base_parameters() const override {
    return {positive("Km_Pa", 1231, 1, "Maxwell spring"),
            positive("Cm_Pa_s", 721, 1, "Maxwell dashpot"),
            positive("Kk_Pa", 24.8, 1, "Kelvin spring"),
            positive("Ck_Pa_s", 11.85, 1, "Kelvin dashpot"),
            signed_param("reference_temperature_C", 150, 100, 1, "temperature of the Burger's parameters", 273.15),
            positive("coke_density_g_cm3", 2.057, 1e3, "coke real density (thesis table 8.1)"),
            positive("pitch_density_g_cm3", 1.31, 1e3, "pitch density (thesis 4.2)")};
  }
  std::vector<EffectSpec> effects() const override {
    return {
        {"rheology.extra_relaxation_mode",
         "1/G* = 1/Km + 1/(i w Cm) + 1/(Kk + i w Ck) + 1/(K2 + i w C2)",
         {positive("K2_Pa", 100, 1, "second Kelvin spring"), positive("C2_Pa_s", 10, 1, "second Kelvin dashpot")},
         "",
         "a second Kelvin element in series (generalised Burger's model) in the complex compliance; "
         "labelled so that it is the element with the shorter retardation time C2/K2 < Ck/Kk"},
        {"rheology.filler_reinforcement",
         "Km, Cm, Kk, Ck -> (1 + 2.5 phi + k phi^2) x; phi = coke volume fraction",
         {signed_param("guth_coefficient", 14.1, 10, 1, "k of the Guth-Gold law (14.1 for spheres)")},
         "coke_content",
         "all four Burger's parameters of the matrix (hence the DEM contact parameters, eq 7.14)"},
        {"rheology.instrument_compliance",
         "1/G*_measured = 1/G*_sample + J_i",
         {positive("instrument_compliance_1_per_MPa", 1, 1e-6, "rheometer compliance J_i")},
         "",
         "a real compliance in series with the sample (the rheometer's frame and clamps)"},
        {"rheology.temperature_shift",
         "Cm, Ck -> a_T x; a_T = exp(Ea/R (1/T - 1/T_ref))",
         {signed_param("activation_energy_kJ_mol", 100, 100, 1e3, "Arrhenius flow activation energy Ea")},
         "temperature",
         "both dashpot viscosities of the Burger's model (Arrhenius shift factor)"},
    };
  }

  static double measured_modulus(const Dataset& d, std::size_t r) {
    double g2 = 0;
    bool any = false;
    for (const auto& c : d.outputs) {
      if (c.quantity == "complex_modulus") return c.values[r];
      g2 += c.values[r] * c.values[r];
      any = true;
    }
    return any ? std::sqrt(g2) : 0;
  }
  /// Complex modulus of one row (SI) for parameters + effects.
  bool row_modulus(const Dataset& d, std::size_t r, const std::vector<double>& base,
                   const std::vector<ActiveEffect>& effects, std::complex<double>& g) const {
    const auto spec = base_parameters();
    const double f = d.input("frequency")->values[r];
    const double omega = two_pi * f;
    const Column* tc = d.input("temperature");
    const Column* cc = d.input("coke_content");
    double p_km = base[km], p_cm = base[cm], p_kk = base[kk], p_ck = base[ck];
    double k2 = 0, c2 = 0;
    bool extra = false;
    if (const auto* e = find_effect(effects, "rheology.extra_relaxation_mode")) {
      k2 = e->values[0];
      c2 = e->values[1];
      extra = true;
    }
    if (const auto* e = find_effect(effects, "rheology.temperature_shift")) {
      const double t = tc ? tc->values[r] : si(spec[t_ref], base[t_ref]);
      const double a = std::exp(e->values[0] * 1e3 / gas_constant * (1 / t - 1 / si(spec[t_ref], base[t_ref])));
      p_cm *= a;
      p_ck *= a;
      c2 *= a;
    }
    if (const auto* e = find_effect(effects, "rheology.filler_reinforcement")) {
      const double c = cc ? cc->values[r] : 0;
      const double vc = c / base[rho_coke], vp = (1 - c) / base[rho_pitch];
      const double phi = vc / (vc + vp);
      const double factor = 1 + 2.5 * phi + e->values[0] * phi * phi;
      if (!(factor > 0)) return false;
      p_km *= factor;
      p_cm *= factor;
      p_kk *= factor;
      p_ck *= factor;
      k2 *= factor;
      c2 *= factor;
    }
    const std::complex<double> i(0, 1);
    std::complex<double> compliance = 1.0 / p_km + 1.0 / (i * omega * p_cm) + 1.0 / (p_kk + i * omega * p_ck);
    if (extra) compliance += 1.0 / (k2 + i * omega * c2);
    if (const auto* e = find_effect(effects, "rheology.instrument_compliance")) compliance += e->values[0] * 1e-6;
    g = 1.0 / compliance;
    return std::isfinite(g.real()) && std::isfinite(g.imag());
  }

  bool predict(const Dataset& d, const std::vector<double>& base, const std::vector<ActiveEffect>& effects,
               std::vector<double>& out) const override {
    const std::size_t n_out = d.outputs.size();
    out.assign(d.n_rows() * n_out, 0);
    for (std::size_t r = 0; r < d.n_rows(); ++r) {
      std::complex<double> g;
      if (!row_modulus(d, r, base, effects, g)) return false;
      for (std::size_t k = 0; k < n_out; ++k) {
        const std::string& q = d.outputs[k].quantity;
        out[r * n_out + k] = q == "complex_modulus" ? std::abs(g) : q == "storage_modulus" ? g.real() : g.imag();
      }
    }
    return true;
  }

  std::vector<std::vector<double>> base_starts(const Dataset& d, const std::vector<double>& declared) const override {
    const auto& f = d.input("frequency")->values;
    const double f_min = *std::min_element(f.begin(), f.end()), f_max = *std::max_element(f.begin(), f.end());
    std::vector<double> g_high, g_low;
    for (std::size_t r = 0; r < d.n_rows(); ++r) {
      if (f[r] == f_max) g_high.push_back(measured_modulus(d, r));
      if (f[r] == f_min) g_low.push_back(measured_modulus(d, r));
    }
    const double km0 = median(g_high), cm0 = median(g_low) / (two_pi * f_min);
    std::vector<std::vector<double>> starts{declared};
    for (double kk_ratio : {1e-3, 1e-2, 1e-1})
      for (double fw : {f_min, f_max}) {
        std::vector<double> s = declared;
        s[km] = km0;
        s[cm] = cm0;
        s[kk] = km0 * kk_ratio;
        s[ck] = s[kk] / (two_pi * fw);
        starts.push_back(s);
      }
    return starts;
  }

  std::vector<std::vector<double>> effect_starts(const Dataset& d, const EffectSpec& e,
                                                 const std::vector<double>& base) const override {
    const auto& f = d.input("frequency")->values;
    const double f_min = *std::min_element(f.begin(), f.end()), f_max = *std::max_element(f.begin(), f.end());
    if (e.id == "rheology.extra_relaxation_mode") {
      std::vector<std::vector<double>> s;
      for (double ratio : {1e-2, 1e-1, 1.0})
        for (double fw : {f_min, std::sqrt(f_min * f_max), f_max})
          s.push_back({base[km] * ratio, base[km] * ratio / (two_pi * fw)});
      return s;
    }
    if (e.id == "rheology.instrument_compliance") {
      double g_max = 0;
      for (std::size_t r = 0; r < d.n_rows(); ++r) g_max = std::max(g_max, measured_modulus(d, r));
      return {{0.01 / g_max * 1e6}, {0.1 / g_max * 1e6}, {0.5 / g_max * 1e6}};
    }
    if (e.id == "rheology.filler_reinforcement") return {{0.0}, {14.1}, {50.0}};
    if (e.id == "rheology.temperature_shift") return {{0.0}, {100.0}, {-50.0}};
    return FamilyModel::effect_starts(d, e, base);
  }

  bool canonicalize(std::vector<double>& base, std::vector<ActiveEffect>& effects,
                    const std::vector<bool>& base_free) const override {
    if (!base_free[kk] || !base_free[ck]) return false;
    for (auto& e : effects)
      if (e.id == "rheology.extra_relaxation_mode" && e.values[1] / e.values[0] > base[ck] / base[kk]) {
        std::swap(e.values[0], base[kk]);
        std::swap(e.values[1], base[ck]);
        return true;
      }
    return false;
  }

  std::vector<Feature> derived_features(const Dataset& d, const std::vector<double>& base) const override {
    Feature lf{"log10_frequency", {}}, level{"modulus_level_log10_Pa", {}}, phase{"phase_angle_deg", {}};
    Feature phi{"coke_volume_fraction", {}};
    const Column* cc = d.input("coke_content");
    for (std::size_t r = 0; r < d.n_rows(); ++r) {
      std::complex<double> g;
      row_modulus(d, r, base, {}, g);
      lf.values.push_back(std::log10(d.input("frequency")->values[r]));
      level.values.push_back(std::log10(std::abs(g)));
      phase.values.push_back(std::arg(g) * 180 / M_PI);
      if (cc) {
        const double c = cc->values[r], vc = c / base[rho_coke], vp = (1 - c) / base[rho_pitch];
        phi.values.push_back(vc / (vc + vp));
      }
    }
    std::vector<Feature> out{lf, level, phase};
    if (cc) out.push_back(phi);
    return out;
  }
};

// ------------------------------------------------------------------------------------------
// Resistivity: cubic-lattice contact network of like grains under axial stress.
class Resistivity : public FamilyModel {
 public:
  enum { rho, youngs, poisson, bulk, t_ref, d_ref, phi_ref, n_base };
  Family family() const override { return Family::resistivity; }
  std::vector<ParameterSpec> base_parameters() const override {
    return {positive("grain_resistivity_uOhm_m", 50, 1e-6, "intrinsic resistivity of the grains"),
            positive("youngs_modulus_GPa", 10, 1e9, "grain Young's modulus (Hertz contact radius)"),
            signed_param("poisson_ratio", 0.2, 1, 1, "grain Poisson ratio"),
            signed_param("bulk_coefficient", 0, 1, 1, "grain bulk path beta (rho beta / R per contact)"),
            signed_param("reference_temperature_C", 25, 100, 1, "temperature of the intrinsic resistivity", 273.15),
            positive("reference_diameter_mm", 1, 1e-3, "grain size of the intrinsic resistivity"),
            positive("reference_solid_fraction", 0.6, 1, "solid fraction of the cubic lattice mapping")};
  }
  std::vector<EffectSpec> effects() const override {
    return {
        {"resistivity.contact_film",
         "R_contact = rho/(2a) + rho_f/(pi a^2)",
         {positive("film_resistance_nOhm_m2", 1, 1e-9, "film (oxide, tar) resistance per contact area rho_f")},
         "",
         "the contact conductance of every contact, in series with the Holm constriction"},
        {"resistivity.plastic_contact_growth",
         "a = sqrt(a_Hertz^2 + F/(pi H))",
         {positive("hardness_MPa", 100, 1e6, "contact hardness H (plastic flow of asperities)")},
         "",
         "the contact radius of every contact (beyond Hertz's elastic law)"},
        {"resistivity.size_dependent_resistivity",
         "rho_grain = rho (d/d_ref)^alpha",
         {signed_param("size_exponent", 0.5, 1, 1, "exponent alpha")},
         "grain_diameter",
         "the intrinsic resistivity of every grain"},
        {"resistivity.bulk_conduction_area",
         "rho_bed -> rho_bed (phi_ref/phi)^n",
         {signed_param("area_exponent", 1, 1, 1, "exponent n of the conducting area fraction")},
         "solid_fraction",
         "the number of conducting grain columns per unit area of the bed"},
        {"resistivity.temperature_dependence",
         "rho_grain = rho (1 + alpha_T (T - T_ref))",
         {signed_param("temperature_coefficient_per_kK", -1, 1, 1e-3, "alpha_T")},
         "temperature",
         "the intrinsic resistivity of every grain"},
    };
  }
  struct Contact {
    double radius, force, grain_radius;
  };
  Contact hertz(const Dataset& d, std::size_t r, const std::vector<double>& base) const {
    const double sigma = d.input("pressure")->values[r];
    const double grain_r = 0.5 * d.input("grain_diameter")->values[r];
    const double force = sigma * 4 * grain_r * grain_r;
    const double e_star = base[youngs] * 1e9 / (2 * (1 - base[poisson] * base[poisson]));
    const double a = std::cbrt(3 * force * (0.5 * grain_r) / (4 * e_star));
    return {a, force, grain_r};
  }
  bool predict(const Dataset& d, const std::vector<double>& base, const std::vector<ActiveEffect>& effects,
               std::vector<double>& out) const override {
    const auto spec = base_parameters();
    out.assign(d.n_rows(), 0);
    const Column* tc = d.input("temperature");
    const Column* pc = d.input("solid_fraction");
    for (std::size_t r = 0; r < d.n_rows(); ++r) {
      const Contact c = hertz(d, r, base);
      double a = c.radius;
      if (const auto* e = find_effect(effects, "resistivity.plastic_contact_growth"))
        a = std::sqrt(a * a + c.force / (M_PI * e->values[0] * 1e6));
      double rho_g = base[rho] * 1e-6;
      if (const auto* e = find_effect(effects, "resistivity.size_dependent_resistivity"))
        rho_g *= std::pow(2 * c.grain_radius / (base[d_ref] * 1e-3), e->values[0]);
      if (const auto* e = find_effect(effects, "resistivity.temperature_dependence")) {
        const double t = tc ? tc->values[r] : si(spec[t_ref], base[t_ref]);
        rho_g *= 1 + e->values[0] * 1e-3 * (t - si(spec[t_ref], base[t_ref]));
      }
      if (!(rho_g > 0)) return false;
      double contact = rho_g / (2 * a) + base[bulk] * rho_g / c.grain_radius;
      if (const auto* e = find_effect(effects, "resistivity.contact_film"))
        contact += e->values[0] * 1e-9 / (M_PI * a * a);
      double bed = 2 * c.grain_radius * contact;
      if (const auto* e = find_effect(effects, "resistivity.bulk_conduction_area")) {
        const double phi = pc ? pc->values[r] : base[phi_ref];
        bed *= std::pow(base[phi_ref] / phi, e->values[0]);
      }
      if (!(bed > 0) || !std::isfinite(bed)) return false;
      out[r] = bed;
    }
    return true;
  }
  std::vector<std::vector<double>> base_starts(const Dataset& d, const std::vector<double>& declared) const override {
    std::vector<double> unit = declared;
    unit[rho] = 1;
    std::vector<double> pred, ratio;
    if (!predict(d, unit, {}, pred)) return {declared};
    for (std::size_t r = 0; r < d.n_rows(); ++r) ratio.push_back(d.outputs[0].values[r] / pred[r]);
    unit[rho] = median(ratio);
    return {declared, unit};
  }
  std::vector<std::vector<double>> effect_starts(const Dataset& d, const EffectSpec& e,
                                                 const std::vector<double>& base) const override {
    std::vector<double> a, f;
    for (std::size_t r = 0; r < d.n_rows(); ++r) {
      const Contact c = hertz(d, r, base);
      a.push_back(c.radius);
      f.push_back(c.force);
    }
    const double a_med = median(a), f_med = median(f);
    if (e.id == "resistivity.contact_film") {
      const double constriction = base[rho] * 1e-6 / (2 * a_med) * M_PI * a_med * a_med * 1e9;
      return {{0.1 * constriction}, {constriction}, {10 * constriction}};
    }
    if (e.id == "resistivity.plastic_contact_growth") {
      const double h = f_med / (M_PI * a_med * a_med) * 1e-6;
      return {{0.3 * h}, {h}, {3 * h}};
    }
    if (e.id == "resistivity.temperature_dependence") return {{0.0}, {-1.0}, {1.0}};
    return {{0.0}, {0.5}, {-0.5}};
  }
  std::vector<Feature> derived_features(const Dataset& d, const std::vector<double>& base) const override {
    Feature lp{"log10_pressure", {}}, ca{"contact_radius_um", {}}, cf{"contact_force_N", {}}, ar{"a_over_R", {}};
    for (std::size_t r = 0; r < d.n_rows(); ++r) {
      const Contact c = hertz(d, r, base);
      lp.values.push_back(std::log10(d.input("pressure")->values[r]));
      ca.values.push_back(c.radius * 1e6);
      cf.values.push_back(c.force);
      ar.values.push_back(c.radius / c.grain_radius);
    }
    return {lp, ca, cf, ar};
  }
};

// ------------------------------------------------------------------------------------------
// Packing: de Larrard's linear packing model of the size classes.
class Packing : public FamilyModel {
 public:
  enum { beta, d_ref, cell_d, mass, n_base };
  Family family() const override { return Family::packing; }
  std::vector<ParameterSpec> base_parameters() const override {
    return {positive("residual_packing_density", 0.6, 1, "beta of every size class (mono-size packing fraction)"),
            positive("reference_diameter_mm", 1, 1e-3, "size at which the declared apparent densities hold"),
            positive("cell_diameter_mm", 37, 1e-3, "container diameter when the data has no cell_diameter"),
            positive("sample_mass_g", 100, 1e-3, "sample mass when the data has no sample_mass")};
  }
  std::vector<EffectSpec> effects() const override {
    return {
        {"packing.size_dependent_density",
         "rho_i = rho_i,declared (d_i/d_ref)^(-kappa)",
         {signed_param("density_size_exponent", 0.05, 0.1, 1, "kappa (> 0: finer grains are denser)")},
         "",
         "the apparent density of each size class: volume fractions y_i and the solid density of the mix"},
        {"packing.wall_effect",
         "beta_i -> beta_i [1 - c_w (1 - (1 - d_i/D)^2)]",
         {signed_param("wall_loosening", 0.12, 0.1, 1, "c_w = 1 - k_w (de Larrard: k_w = 0.88)")},
         "",
         "the residual packing density of each class (loose layer of width d_i/2 at the container wall); "
         "acts through d_i/D even at one container diameter (cell_diameter column or cell_diameter_mm)"},
        {"packing.bed_height",
         "rho_bulk -> rho_bulk (1 - c_h d_mean / h), h = m / (rho_bulk pi D^2 / 4)",
         {signed_param("top_layer_coefficient", 0.2, 0.1, 1, "c_h: loose top and floor layers in grain diameters")},
         "",
         "the bulk density of the bed (loose layers at the free surface and floor of a short bed); "
         "acts through d_mean/h even at one sample mass (sample_mass column or sample_mass_g)"},
        {"packing.fines_cohesion",
         "beta_i -> beta_i [1 - c_f (d_ref/d_i)^2]",
         {signed_param("cohesion_coefficient", 0.02, 0.01, 1, "c_f: cohesive loosening (van der Waals / weight ~ 1/d^2)")},
         "",
         "the residual packing density of each class"},
    };
  }
  struct RowResult {
    double bulk_density, packing_fraction, mean_diameter, fines_fraction, d_max, cell, bed_height;
  };
  bool row(const Dataset& d, std::size_t r, const std::vector<double>& base, const std::vector<ActiveEffect>& effects,
           RowResult& out) const {
    const auto classes = d.inputs_of("mass_fraction");
    const Column* cell_col = d.input("cell_diameter");
    const Column* mass_col = d.input("sample_mass");
    const double cell = cell_col ? cell_col->values[r] : base[cell_d] * 1e-3;
    const double m = mass_col ? mass_col->values[r] : base[mass] * 1e-3;
    const double dref = base[d_ref] * 1e-3;
    const std::size_t n = classes.size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return classes[a]->diameter > classes[b]->diameter; });
    std::vector<double> dia(n), w(n), rho(n), b(n), y(n);
    double wsum = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Column* c = classes[order[k]];
      dia[k] = c->diameter;
      w[k] = c->values[r];
      wsum += w[k];
      rho[k] = c->apparent_density;
      if (const auto* e = find_effect(effects, "packing.size_dependent_density"))
        rho[k] *= std::pow(dia[k] / dref, -e->values[0]);
      b[k] = base[beta];
      if (const auto* e = find_effect(effects, "packing.wall_effect")) {
        const double x = std::min(1.0, dia[k] / cell);
        b[k] *= 1 - e->values[0] * (1 - (1 - x) * (1 - x));
      }
      if (const auto* e = find_effect(effects, "packing.fines_cohesion"))
        b[k] *= 1 - e->values[0] * (dref / dia[k]) * (dref / dia[k]);
      if (!(b[k] > 0 && b[k] < 1) || !(rho[k] > 0)) return false;
    }
    if (!(wsum > 0)) return false;
    double vsum = 0;
    for (std::size_t k = 0; k < n; ++k) vsum += w[k] / wsum / rho[k];
    for (std::size_t k = 0; k < n; ++k) y[k] = w[k] / wsum / rho[k] / vsum;
    // Linear packing model: gamma_i for class i dominant; coarse j < i (wall effect b_ij),
    // fine j > i (loosening a_ij); de Larrard (1999) interaction functions.
    double gamma = 1e300;
    for (std::size_t i = 0; i < n; ++i) {
      if (y[i] <= 0) continue;
      double denominator = 1;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        if (j < i) {
          const double bij = 1 - std::pow(1 - dia[i] / dia[j], 1.50);
          denominator -= (1 - b[i] + bij * b[i] * (1 - 1 / b[j])) * y[j];
        } else {
          const double aij = std::sqrt(1 - std::pow(1 - dia[j] / dia[i], 1.02));
          denominator -= (1 - aij * b[i] / b[j]) * y[j];
        }
      }
      if (!(denominator > 0)) return false;
      gamma = std::min(gamma, b[i] / denominator);
    }
    double dmean = 0;
    for (std::size_t k = 0; k < n; ++k) dmean += y[k] * dia[k];
    const double solid = 1 / vsum;  // mass-weighted harmonic mean of the class densities
    double bulk = gamma * solid;
    const double area = M_PI * cell * cell / 4;
    const double h = m / (bulk * area);
    if (const auto* e = find_effect(effects, "packing.bed_height")) bulk *= 1 - e->values[0] * dmean / h;
    if (!(bulk > 0) || !std::isfinite(bulk)) return false;
    out = {bulk, gamma, dmean, y[n - 1], dia[0], cell, h};
    return true;
  }
  bool predict(const Dataset& d, const std::vector<double>& base, const std::vector<ActiveEffect>& effects,
               std::vector<double>& out) const override {
    out.assign(d.n_rows(), 0);
    for (std::size_t r = 0; r < d.n_rows(); ++r) {
      RowResult rr;
      if (!row(d, r, base, effects, rr)) return false;
      out[r] = rr.bulk_density;
    }
    return true;
  }
  std::vector<std::vector<double>> base_starts(const Dataset& d, const std::vector<double>& declared) const override {
    std::vector<double> pred, ratio;
    if (!predict(d, declared, {}, pred)) return {declared};
    for (std::size_t r = 0; r < d.n_rows(); ++r) ratio.push_back(d.outputs[0].values[r] / pred[r]);
    std::vector<double> s = declared;
    s[beta] = std::min(0.95, declared[beta] * median(ratio));
    return {declared, s};
  }
  std::vector<std::vector<double>> effect_starts(const Dataset&, const EffectSpec& e,
                                                 const std::vector<double>&) const override {
    if (e.id == "packing.size_dependent_density") return {{0.0}, {0.1}, {-0.1}};
    if (e.id == "packing.wall_effect") return {{0.0}, {0.1}, {0.4}};
    if (e.id == "packing.bed_height") return {{0.0}, {0.2}, {1.0}};
    return {{0.0}, {0.02}, {0.1}};
  }
  std::vector<Feature> derived_features(const Dataset& d, const std::vector<double>& base) const override {
    Feature dm{"mean_diameter_mm", {}}, ff{"fines_volume_fraction", {}}, dd{"d_over_D", {}}, bh{"bed_height_mm", {}},
        pf{"packing_fraction", {}};
    for (std::size_t r = 0; r < d.n_rows(); ++r) {
      RowResult rr{};
      row(d, r, base, {}, rr);
      dm.values.push_back(rr.mean_diameter * 1e3);
      ff.values.push_back(rr.fines_fraction);
      dd.values.push_back(rr.d_max / rr.cell);
      bh.values.push_back(rr.bed_height * 1e3);
      pf.values.push_back(rr.packing_fraction);
    }
    return {dm, ff, dd, bh, pf};
  }
};

}  // namespace

std::vector<std::vector<double>> FamilyModel::base_starts(const Dataset&, const std::vector<double>& declared) const {
  return {declared};
}

std::vector<std::vector<double>> FamilyModel::effect_starts(const Dataset&, const EffectSpec& e,
                                                            const std::vector<double>&) const {
  std::vector<double> s;
  for (const auto& p : e.parameters) s.push_back(p.default_value);
  return {s};
}

EffectSpec FamilyModel::effect(const std::string& id) const {
  std::string names;
  for (const auto& e : effects()) {
    if (e.id == id) return e;
    names += (names.empty() ? "" : ", ") + e.id;
  }
  throw dem::InputError("effect '" + id + "' is not in the " + family_name(family()) + " catalog (" + names +
                        "; see docs/effects.md)");
}

int FamilyModel::base_index(const std::string& name) const {
  const auto spec = base_parameters();
  for (std::size_t k = 0; k < spec.size(); ++k)
    if (spec[k].name == name) return int(k);
  return -1;
}

std::unique_ptr<FamilyModel> make_family(Family f) {
  switch (f) {
    case Family::rheology: return std::make_unique<Rheology>();
    case Family::resistivity: return std::make_unique<Resistivity>();
    case Family::packing: return std::make_unique<Packing>();
  }
  return nullptr;
}

}  // namespace models::loop
