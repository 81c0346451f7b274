#pragma once
// Parameters shared by `anode compact` and `anode penetrate` (thesis section 8.6.3): the coke
// grains (a clump library sized to a diameter range) and the Burger's phase (pitch or binder
// matrix), whose four elements are looked up in burgers_parameters.csv by material,
// temperature and source table.
#include <deal.II/base/parameter_handler.h>

#include <string>

#include "dem/scenes/pitch_compaction.h"

namespace anode {

/// Subsection "Coke".
void declare_mixture_coke(dealii::ParameterHandler& prm, const std::string& library, double d_min_mm,
                          double d_max_mm, double mass_g);
/// Reads "Coke" (the library's shapes included); Coke/mass_g is used by the compaction only.
dem::CokePhase read_mixture_coke(dealii::ParameterHandler& prm);

/// Subsection "Binder".
void declare_mixture_binder(dealii::ParameterHandler& prm, double element_radius_mm, double mass_g);
/// One Burger's phase of the list Binder/cases ("material temperature", comma separated), with the
/// rest of "Binder". Throws InputError if the table has no such row.
struct BinderCase {
  std::string material;
  double temperature_C = 0;
  dem::BinderPhase phase;
};
std::vector<BinderCase> read_mixture_binders(dealii::ParameterHandler& prm);

/// The Burger's elements of `material` at `temperature_C` from `source` in the reference CSV.
dem::BurgersElements lookup_burgers(const std::string& csv, const std::string& material, double temperature_C,
                                    const std::string& source);

}  // namespace anode
