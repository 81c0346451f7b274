#include "common/mixture_parameters.h"

#include <cmath>
#include <sstream>

#include "common/parameters.h"
#include "dem/core/error.h"
#include "dem/io/csv_reader.h"
#include "dem/particles/clump_library.h"

namespace anode {

using dealii::ParameterHandler;

void declare_mixture_coke(ParameterHandler& prm, const std::string& library, double d_min_mm, double d_max_mm,
                          double mass_g) {
  prm.enter_subsection("Coke");
  declare_text(prm, "clump_library", library, "Coke clump library (directory with clumps.csv).");
  declare_real(prm, "diameter_min_mm", d_min_mm, 1e-4, 1e3, "Smallest volume-equivalent grain diameter [mm].");
  declare_real(prm, "diameter_max_mm", d_max_mm, 1e-4, 1e3, "Largest volume-equivalent grain diameter [mm].");
  declare_real(prm, "mass_g", mass_g, 0, 1e4, "Coke mass [g] (grains added until closest; compaction only).");
  declare_real(prm, "density", 2057, 1, 1e5, "Coke real density [kg/m^3] (table 8.1).");
  declare_real(prm, "contact_stiffness_N_per_m", 1e4, 1e-6, 1e12,
               "Coke-coke and coke-wall pair stiffness k_n = k_s [N/m] (thesis 1e4, section 5.5).");
  declare_real(prm, "friction", 0.27, 0, 10, "Coke-coke Coulomb coefficient (angle of repose, 5.6.1).");
  declare_real(prm, "wall_friction", 0.45, 0, 10, "Coke-wall Coulomb coefficient (tilting plate, 5.6.1).");
  declare_real(prm, "restitution", 0.5, 1e-3, 1, "Coke coefficient of restitution.");
  prm.leave_subsection();
}

dem::CokePhase read_mixture_coke(ParameterHandler& prm) {
  dem::CokePhase c;
  prm.enter_subsection("Coke");
  const std::string library = prm.get("clump_library");
  c.diameter_min = 1e-3 * prm.get_double("diameter_min_mm");
  c.diameter_max = 1e-3 * prm.get_double("diameter_max_mm");
  c.mass = 1e-3 * prm.get_double("mass_g");
  c.density = prm.get_double("density");
  c.contact_stiffness = prm.get_double("contact_stiffness_N_per_m");
  c.friction = prm.get_double("friction");
  c.wall_friction = prm.get_double("wall_friction");
  c.restitution = prm.get_double("restitution");
  prm.leave_subsection();
  if (!(c.diameter_max >= c.diameter_min))
    throw dem::InputError(dem::cat("Coke: diameter_max_mm = ", c.diameter_max * 1e3, " is below diameter_min_mm = ",
                                   c.diameter_min * 1e3));
  c.shapes = dem::read_clump_library(library).templates();
  return c;
}

void declare_mixture_binder(ParameterHandler& prm, double element_radius_mm, double mass_g) {
  prm.enter_subsection("Binder");
  declare_text(prm, "cases", "pitch 150",
               "Burger's phases to run, comma separated 'material temperature_C' (rows of the parameter table), "
               "e.g. 'pitch 135, pitch 140, pitch 145, pitch 150, binder_matrix 150'.");
  declare_text(prm, "parameter_table", std::string(ANODE_REFERENCE_DIR) + "/burgers_parameters.csv",
               "Burger's parameter table (material, temperature_C, Km_Pa, Cm_Pa_s, Kk_Pa, Ck_Pa_s, source).");
  declare_text(prm, "source", "table_8.4", "Source column of the rows to use (table_8.4 or table_7.1).");
  declare_real(prm, "element_radius_mm", element_radius_mm, 1e-4, 100, "Radius of the binder elements [mm].");
  declare_real(prm, "mass_g", mass_g, 0, 1e4, "Binder mass [g] (element count = mass / element mass; compaction only).");
  declare_real(prm, "density", 1310, 1, 1e5, "Binder density [kg/m^3] (pitch 1310, table 8.2).");
  declare_real(prm, "density_scale", 1, 1e-6, 1e12,
               "Mass scaling of the elements in the dynamics only (time step); porosity and masses use the "
               "real density.");
  declare_real(prm, "binder_matrix_density_scale", 10, 1e-6, 1e12,
               "Mass scaling used instead of density_scale for the binder_matrix cases (its Km is 5e4 times "
               "pitch's: without it the binder alone sets a 3x smaller time step).");
  declare_real(prm, "friction", 0.5, 0, 10, "Coulomb coefficient of the Burger's contacts.");
  prm.leave_subsection();
}

dem::BurgersElements lookup_burgers(const std::string& csv, const std::string& material, double temperature_C,
                                    const std::string& source) {
  const dem::io::CsvFile table(csv);
  const std::size_t cm = table.column("material"), ct = table.column("temperature_C"), cs = table.column("source");
  const std::size_t km = table.column("Km_Pa"), cvm = table.column("Cm_Pa_s"), kk = table.column("Kk_Pa"),
                    cvk = table.column("Ck_Pa_s");
  for (std::size_t r = 0; r < table.n_rows(); ++r)
    if (table.text(r, cm) == material && table.text(r, cs) == source &&
        std::abs(table.number(r, ct) - temperature_C) < 1e-9)
      return {table.number(r, km), table.number(r, cvm), table.number(r, kk), table.number(r, cvk)};
  throw dem::InputError(dem::cat("Binder: no row '", material, "' at ", temperature_C, " C with source '", source,
                                 "' in ", csv));
}

std::vector<BinderCase> read_mixture_binders(ParameterHandler& prm) {
  prm.enter_subsection("Binder");
  const std::string cases = prm.get("cases"), table = prm.get("parameter_table"), source = prm.get("source");
  dem::BinderPhase base;
  base.element_radius = 1e-3 * prm.get_double("element_radius_mm");
  base.mass = 1e-3 * prm.get_double("mass_g");
  base.density = prm.get_double("density");
  base.density_scale = prm.get_double("density_scale");
  const double binder_scale = prm.get_double("binder_matrix_density_scale");
  base.friction = prm.get_double("friction");
  prm.leave_subsection();
  std::vector<BinderCase> out;
  std::stringstream list(cases);
  for (std::string item; std::getline(list, item, ',');) {
    std::stringstream words(item);
    BinderCase c;
    std::string rest;
    if (!(words >> c.material >> c.temperature_C) || (words >> rest))
      throw dem::InputError("Binder/cases: '" + item + "' is not 'material temperature_C'");
    c.phase = base;
    c.phase.name = c.material;
    if (c.material == "binder_matrix") c.phase.density_scale = binder_scale;
    c.phase.burgers.normal = lookup_burgers(table, c.material, c.temperature_C, source);
    c.phase.burgers.tangential = c.phase.burgers.normal;  // same values in both directions (section 7.6)
    out.push_back(c);
  }
  if (out.empty()) throw dem::InputError("Binder/cases is empty");
  return out;
}

}  // namespace anode
