#include "dem/particles/recipe.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "dem/core/error.h"
#include "dem/io/csv_reader.h"

namespace dem {

namespace {

constexpr real mm = 1e-3;
constexpr real g_per_cm3 = 1e3;  // [kg/m^3]

// Uniform double in [0, 1) from the top 53 bits (portable: std::uniform_real_distribution is
// not specified bit for bit across standard libraries).
real uniform01(std::mt19937_64& rng) { return real(rng() >> 11) * (1.0 / 9007199254740992.0); }

real sphere_mass(real d, real rho) { return rho * pi * d * d * d / 6.0; }

// "-4+8" -> (4, 8); throws if malformed.
std::pair<int, int> parse_meshes(const std::string& name) {
  int upper = 0, lower = 0;
  char sign_a = 0, sign_b = 0;
  int consumed = 0;
  if (std::sscanf(name.c_str(), "%c%d%c%d%n", &sign_a, &upper, &sign_b, &lower, &consumed) != 4 ||
      sign_a != '-' || sign_b != '+' || consumed != int(name.size()) || upper <= 0 ||
      lower <= upper)
    throw InputError(cat("size fraction '", name,
                         "' is not of the form -A+B with mesh numbers A < B (e.g. -4+8)"));
  return {upper, lower};
}

// A diameter drawn from a fraction's model.
class DiameterSampler {
 public:
  DiameterSampler(const SizeFraction& f, const std::vector<DiameterInterval>* measured,
                  DiameterModel model, real measured_scale)
      : fraction_(f), measured_(measured), model_(model), scale_(measured_scale) {
    if (measured_) {
      real c = 0;
      for (const auto& i : *measured_) cumulative_.push_back(c += i.number_fraction);
      d_lo_ = scale_ * measured_->front().d_lo;
      d_hi_ = scale_ * measured_->back().d_hi;
    } else {
      d_lo_ = f.d_min;
      d_hi_ = f.d_max;
    }
  }
  real operator()(std::mt19937_64& rng) const {
    if (measured_) {
      const real u = uniform01(rng) * cumulative_.back();
      std::size_t k = std::size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), u) -
                                  cumulative_.begin());
      k = std::min(k, measured_->size() - 1);
      const auto& i = (*measured_)[k];
      return scale_ * (i.d_lo + uniform01(rng) * (i.d_hi - i.d_lo));
    }
    const real u = uniform01(rng);
    if (model_ == DiameterModel::uniform_number) return d_lo_ + u * (d_hi_ - d_lo_);
    // uniform_mass: mass density in d constant -> number density ~ d^-3; inverse CDF of
    // p(d) ~ d^-3 on [a, b]: d = (a^-2 - u (a^-2 - b^-2))^(-1/2).
    const real a2 = 1 / (d_lo_ * d_lo_), b2 = 1 / (d_hi_ * d_hi_);
    return 1 / std::sqrt(a2 - u * (a2 - b2));
  }
  real d_lo() const { return d_lo_; }
  real d_hi() const { return d_hi_; }
  std::string describe() const {
    if (measured_) return "measured number distribution (table 5.1), uniform inside intervals";
    return model_ == DiameterModel::uniform_number
               ? "uniform by number between the sieve openings (assumed)"
               : "mass uniform in diameter between the sieve openings (assumed)";
  }

 private:
  const SizeFraction& fraction_;
  const std::vector<DiameterInterval>* measured_;
  DiameterModel model_;
  real scale_ = 1;
  std::vector<real> cumulative_;
  real d_lo_ = 0, d_hi_ = 0;
};

class ShapeSampler {
 public:
  explicit ShapeSampler(const ShapeSelection& s) : selection_(s) {
    if (s.n_shapes == 0) throw InputError("shape library size n_shapes = 0 must be >= 1");
    if (s.target_mean_sphericity > 0) {
      if (s.sphericity.size() != s.n_shapes)
        throw InputError(cat("shape selection: ", s.sphericity.size(),
                             " sphericities given for n_shapes = ", s.n_shapes));
      const auto p = tilted_shape_weights(s.sphericity, s.target_mean_sphericity);
      real c = 0;
      for (real q : p) cumulative_.push_back(c += q);
    }
  }
  std::uint32_t operator()(std::mt19937_64& rng) const {
    if (cumulative_.empty())
      return std::uint32_t(std::min<std::uint64_t>(
          std::uint64_t(uniform01(rng) * selection_.n_shapes), selection_.n_shapes - 1));
    const real u = uniform01(rng) * cumulative_.back();
    const auto k = std::size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), u) -
                               cumulative_.begin());
    return std::uint32_t(std::min<std::size_t>(k, selection_.n_shapes - 1));
  }
  real sphericity(std::uint32_t k) const {
    return selection_.sphericity.size() > k ? selection_.sphericity[k] : 0;
  }

 private:
  const ShapeSelection& selection_;
  std::vector<real> cumulative_;
};

}  // namespace

real sieve_opening(int mesh) {
  // Openings as printed in the thesis tables 4.1, 6.1, 6.2 (older ASTM E11 roundings).
  switch (mesh) {
    case 4: return 4.76 * mm;
    case 6: return 3.36 * mm;
    case 8: return 2.38 * mm;
    case 14: return 1.41 * mm;
    case 30: return 0.595 * mm;
    case 50: return 0.297 * mm;
    case 100: return 0.149 * mm;
    case 200: return 0.074 * mm;
    default:
      throw InputError(cat("sieve mesh ", mesh,
                           " is not in the thesis table (4, 6, 8, 14, 30, 50, 100, 200)"));
  }
}

SizeFraction fraction_from_sieves(const std::string& name, real apparent_density) {
  const auto [upper, lower] = parse_meshes(name);
  return {name, sieve_opening(lower), sieve_opening(upper), apparent_density};
}

const SizeFraction& GrainCatalogue::fraction(const std::string& name) const {
  for (const auto& f : fractions)
    if (f.name == name) return f;
  std::string known;
  for (const auto& f : fractions) known += (known.empty() ? "" : ", ") + f.name;
  throw InputError(cat("unknown size fraction '", name, "' (known: ", known, ")"));
}

void GrainCatalogue::add(const SizeFraction& fraction) {
  for (auto& f : fractions)
    if (f.name == fraction.name) {
      f = fraction;
      return;
    }
  fractions.push_back(fraction);
}

std::vector<SizeFraction> read_size_fractions(const std::filesystem::path& path) {
  const io::CsvFile csv(path);
  const auto c_name = csv.column("fraction_mesh"), c_lo = csv.column("d_min_mm"),
             c_hi = csv.column("d_max_mm"), c_rho = csv.column("apparent_density_g_cm3");
  std::vector<SizeFraction> out;
  for (std::size_t r = 0; r < csv.n_rows(); ++r) {
    SizeFraction f;
    f.name = csv.text(r, c_name);
    try {
      parse_meshes(f.name);
    } catch (const InputError& e) {
      throw InputError(csv.where(r, c_name) + e.what());
    }
    f.d_min = csv.number(r, c_lo) * mm;
    f.d_max = csv.number(r, c_hi) * mm;
    if (!(f.d_min > 0)) throw InputError(csv.where(r, c_lo) + "d_min must be > 0");
    if (!(f.d_max > f.d_min))
      throw InputError(csv.where(r, c_hi) + cat("d_max = ", f.d_max / mm,
                                                " mm must exceed d_min = ", f.d_min / mm, " mm"));
    f.apparent_density = csv.number_or(r, c_rho, 0) * g_per_cm3;
    if (f.apparent_density < 0)
      throw InputError(csv.where(r, c_rho) + "apparent density must be > 0 (or empty)");
    for (const auto& g : out)
      if (g.name == f.name) throw InputError(csv.where(r, c_name) + "fraction listed twice");
    out.push_back(f);
  }
  if (out.empty()) throw InputError(cat(path.string(), ": no size fractions"));
  return out;
}

std::map<std::string, std::vector<DiameterInterval>> read_within_fraction_distributions(
    const std::filesystem::path& path) {
  const io::CsvFile csv(path);
  const auto c_name = csv.column("fraction_mesh"), c_lo = csv.column("d_lo_mm"),
             c_hi = csv.column("d_hi_mm"), c_pc = csv.column("percent");
  std::map<std::string, std::vector<DiameterInterval>> out;
  std::map<std::string, std::size_t> last_row;
  for (std::size_t r = 0; r < csv.n_rows(); ++r) {
    const std::string name = csv.text(r, c_name);
    try {
      parse_meshes(name);
    } catch (const InputError& e) {
      throw InputError(csv.where(r, c_name) + e.what());
    }
    DiameterInterval i;
    i.d_lo = csv.number(r, c_lo) * mm;
    i.d_hi = csv.number(r, c_hi) * mm;
    i.number_fraction = csv.number(r, c_pc) / 100;
    if (!(i.d_lo > 0)) throw InputError(csv.where(r, c_lo) + "d_lo must be > 0");
    if (!(i.d_hi > i.d_lo)) throw InputError(csv.where(r, c_hi) + "d_hi must exceed d_lo");
    if (i.number_fraction < 0) throw InputError(csv.where(r, c_pc) + "percent must be >= 0");
    auto& list = out[name];
    if (!list.empty() && i.d_lo < list.back().d_hi - 1e-12)
      throw InputError(csv.where(r, c_lo) +
                       cat("interval starts at ", i.d_lo / mm, " mm, below the previous one's end ",
                           list.back().d_hi / mm, " mm (intervals must be ascending)"));
    list.push_back(i);
    last_row[name] = r;
  }
  for (auto& [name, list] : out) {
    real sum = 0;
    for (const auto& i : list) sum += i.number_fraction;
    if (std::abs(sum - 1) > 0.01)
      throw InputError(csv.where(last_row[name]) +
                       cat("percentages of fraction ", name, " sum to ", 100 * sum,
                           ", expected 100 +- 1"));
    for (auto& i : list) i.number_fraction /= sum;
  }
  return out;
}

std::vector<Recipe> read_recipes(const std::filesystem::path& path) {
  const io::CsvFile csv(path);
  const auto c_name = csv.column("recipe");
  const auto c_vbd = csv.find_column("vbd_g_cm3");
  const auto c_res = csv.find_column("resistivity_uohm_m");
  // Fraction columns: w_A_B -> -A+B.
  std::vector<std::pair<std::size_t, std::string>> weight_columns;
  for (std::size_t k = 0; k < csv.header().size(); ++k) {
    const std::string& h = csv.header()[k];
    if (h.rfind("w_", 0) != 0) continue;
    const auto sep = h.find('_', 2);
    const std::string name =
        sep == std::string::npos ? "" : "-" + h.substr(2, sep - 2) + "+" + h.substr(sep + 1);
    try {
      parse_meshes(name);
    } catch (const InputError&) {
      throw InputError(cat(path.string(), ": header column ", k + 1, " '", h,
                           "' is not of the form w_A_B (weight percent of fraction -A+B)"));
    }
    weight_columns.push_back({k, name});
  }
  if (weight_columns.empty())
    throw InputError(cat(path.string(), ": no weight columns w_A_B in the header"));
  std::vector<Recipe> out;
  for (std::size_t r = 0; r < csv.n_rows(); ++r) {
    Recipe recipe;
    recipe.name = csv.text(r, c_name);
    if (recipe.name.empty()) throw InputError(csv.where(r, c_name) + "empty recipe name");
    for (const auto& q : out)
      if (q.name == recipe.name) throw InputError(csv.where(r, c_name) + "recipe listed twice");
    real sum = 0;
    for (const auto& [k, name] : weight_columns) {
      const real w = csv.number_or(r, k, 0);
      if (w < 0 || w > 100)
        throw InputError(csv.where(r, k) + cat("weight ", w, " % must be in [0, 100]"));
      sum += w;
      if (w > 0) recipe.components.push_back({name, w});
    }
    if (std::abs(sum - 100) > 1)
      throw InputError(csv.where(r) + cat("weights of recipe ", recipe.name, " sum to ", sum,
                                          " %, expected 100 +- 1"));
    for (auto& c : recipe.components) c.mass_fraction /= sum;
    if (c_vbd) recipe.measured_vbd = csv.number_or(r, *c_vbd, recipe.measured_vbd) * g_per_cm3;
    if (c_res)
      recipe.measured_resistivity =
          csv.number_or(r, *c_res, recipe.measured_resistivity) * 1e-6;  // uohm m -> ohm m
    out.push_back(std::move(recipe));
  }
  if (out.empty()) throw InputError(cat(path.string(), ": no recipes"));
  return out;
}

GrainCatalogue read_grain_catalogue(const std::filesystem::path& reference_directory) {
  GrainCatalogue c;
  c.fractions = read_size_fractions(reference_directory / "size_fractions.csv");
  // Chapter 5 fractions (vbd_chapter5.csv header comment: -4+6 1.377, -6+14 1.532 g/cm^3).
  c.add(fraction_from_sieves("-4+6", 1.377 * g_per_cm3));
  c.add(fraction_from_sieves("-6+14", 1.532 * g_per_cm3));
  const auto psd = reference_directory / "psd_within_fraction_ch5.csv";
  if (std::filesystem::exists(psd)) c.distributions = read_within_fraction_distributions(psd);
  for (const auto& [name, list] : c.distributions) c.fraction(name);  // must be known
  return c;
}

const Recipe& find_recipe(const std::vector<Recipe>& recipes, const std::string& name) {
  for (const auto& r : recipes)
    if (r.name == name) return r;
  std::string known;
  for (const auto& r : recipes) known += (known.empty() ? "" : ", ") + r.name;
  throw InputError(cat("unknown recipe '", name, "' (known: ", known, ")"));
}

Recipe mono_fraction_recipe(const std::string& fraction) {
  Recipe r;
  r.name = fraction;
  r.components.push_back({fraction, 1.0});
  return r;
}

real Population::total_mass() const {
  real m = 0;
  for (const auto& b : bodies) m += b.mass;
  return m;
}

real Population::total_volume() const {
  real v = 0;
  for (const auto& b : bodies) v += b.volume();
  return v;
}

std::vector<real> tilted_shape_weights(const std::vector<real>& sphericity, real target) {
  if (sphericity.empty()) throw InputError("tilted_shape_weights: no sphericities");
  const auto [lo_it, hi_it] = std::minmax_element(sphericity.begin(), sphericity.end());
  const real lo = *lo_it, hi = *hi_it;
  if (!(target > lo && target < hi))
    throw InputError(cat("target mean sphericity ", target, " must lie strictly inside the ",
                         "library's range (", lo, ", ", hi, ")"));
  const real mid = 0.5 * (lo + hi);
  auto weights = [&](real lambda) {
    std::vector<real> p(sphericity.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = std::exp(lambda * (sphericity[i] - mid));
    const real s = std::accumulate(p.begin(), p.end(), 0.0);
    for (auto& q : p) q /= s;
    return p;
  };
  auto mean = [&](const std::vector<real>& p) {
    real m = 0;
    for (std::size_t i = 0; i < p.size(); ++i) m += p[i] * sphericity[i];
    return m;
  };
  // The tilted mean is monotone in lambda; bracket, then bisect.
  real a = -1, b = 1;
  const real span = hi - lo;
  while (mean(weights(a)) > target) a *= 2;
  while (mean(weights(b)) < target) b *= 2;
  for (int it = 0; it < 200 && b - a > 1e-12 / span; ++it) {
    const real c = 0.5 * (a + b);
    (mean(weights(c)) < target ? a : b) = c;
  }
  return weights(0.5 * (a + b));
}

Population generate_population(const Recipe& recipe, const GrainCatalogue& catalogue,
                               const PopulationOptions& options) {
  if (!(options.measured_diameter_scale > 0))
    throw InputError(cat("measured_diameter_scale = ", options.measured_diameter_scale,
                         " must be > 0"));
  if (!(options.sample_mass > 0))
    throw InputError(cat("sample mass = ", options.sample_mass, " kg must be > 0"));
  if (recipe.components.empty()) throw InputError(cat("recipe ", recipe.name, " is empty"));
  Population pop;
  pop.recipe = recipe.name;
  // Validate everything before drawing.
  for (const auto& c : recipe.components) {
    const SizeFraction& f = catalogue.fraction(c.fraction);
    if (!(f.apparent_density > 0))
      throw InputError(cat("recipe ", recipe.name, " uses fraction ", f.name, " (",
                           100 * c.mass_fraction,
                           " %), whose apparent density is not given in the reference"));
    if (!(c.mass_fraction > 0 && c.mass_fraction <= 1))
      throw InputError(cat("recipe ", recipe.name, ": mass fraction of ", f.name, " = ",
                           c.mass_fraction, " must be in (0, 1]"));
    pop.fractions.push_back(f);
  }
  if (pop.fractions.size() > 65535) throw InputError("more than 65535 fractions");

  std::mt19937_64 rng(options.seed);
  for (std::size_t k = 0; k < recipe.components.size(); ++k) {
    const SizeFraction& f = pop.fractions[k];
    const std::vector<DiameterInterval>* measured = nullptr;
    if (options.use_measured_distributions) {
      auto it = catalogue.distributions.find(f.name);
      if (it != catalogue.distributions.end()) measured = &it->second;
    }
    const DiameterSampler draw(f, measured, options.default_model,
                               options.measured_diameter_scale);
    auto sel = options.shapes_per_fraction.find(f.name);
    const ShapeSampler shape(sel != options.shapes_per_fraction.end() ? sel->second
                                                                      : options.shapes);
    // One stream per fraction, so adding a fraction does not change the others' bodies.
    std::mt19937_64 frng(options.seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull * (k + 1));

    FractionSummary s;
    s.fraction = f.name;
    s.target_mass = recipe.components[k].mass_fraction * options.sample_mass;
    s.distribution = draw.describe();
    const real rho = f.apparent_density;
    const real m_min = sphere_mass(draw.d_lo(), rho), m_max = sphere_mass(draw.d_hi(), rho);
    real mass = 0, sum_d = 0, sum_psi = 0;
    s.min_diameter = 1e300;
    s.max_diameter = 0;
    auto add = [&](real d) {
      BodySpec b;
      b.fraction = std::uint16_t(k);
      b.diameter = d;
      b.mass = sphere_mass(d, rho);
      b.shape_index = shape(frng);
      pop.bodies.push_back(b);
      mass += b.mass;
      sum_d += d;
      sum_psi += shape.sphericity(b.shape_index);
      s.min_diameter = std::min(s.min_diameter, d);
      s.max_diameter = std::max(s.max_diameter, d);
      ++s.n_bodies;
    };
    while (true) {
      const real d = draw(frng);
      if (mass + sphere_mass(d, rho) <= s.target_mass) {
        add(d);
        continue;
      }
      // Closure: one body carries the remainder if its diameter is in range.
      const real rest = s.target_mass - mass;
      if (rest >= m_min && rest <= m_max) add(std::cbrt(6 * rest / (pi * rho)));
      break;
    }
    s.generated_mass = mass;
    s.mean_diameter = s.n_bodies ? sum_d / s.n_bodies : 0;
    s.mean_sphericity = s.n_bodies ? sum_psi / s.n_bodies : 0;
    if (!s.n_bodies) s.min_diameter = 0;
    pop.summary.push_back(s);
  }
  if (options.shuffle)  // Fisher-Yates with our own uniform draw (std::shuffle is not portable)
    for (std::size_t i = pop.bodies.size(); i > 1; --i) {
      const auto j = std::min<std::size_t>(std::size_t(uniform01(rng) * i), i - 1);
      std::swap(pop.bodies[i - 1], pop.bodies[j]);
    }
  return pop;
}

}  // namespace dem
