#pragma once
// Parameter sections shared by the DEM subcommands: materials, contact law, time stepping,
// output. Each declare_* has a matching read_* that returns the library's own struct.
#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <string>

#include "common/command.h"
#include "dem/integrate/simulation.h"
#include "dem/particles/material.h"

namespace anode {

/// Section `section` (e.g. "Particle material") with density, stiffnesses, moduli, friction...
void declare_material(dealii::ParameterHandler& prm, const std::string& section,
                      const dem::Material& defaults);
dem::Material read_material(dealii::ParameterHandler& prm, const std::string& section,
                            const std::string& name);

/// Section "Contact": normal model, rolling resistance switch, particle-wall overrides.
void declare_contact(dealii::ParameterHandler& prm);
dem::ContactModelChoice read_contact(dealii::ParameterHandler& prm);

/// Section "Time": time_step_s, duration_s, time_step_safety, gravity_m_s2.
void declare_time(dealii::ParameterHandler& prm, double time_step, double duration);
dem::SimulationSettings read_time(dealii::ParameterHandler& prm, double* duration);

/// Section "Output": directory, snapshot_interval_s, checkpoint_interval_s.
void declare_output(dealii::ParameterHandler& prm, const std::string& default_directory,
                    double snapshot_interval);
struct OutputSettings {
  std::filesystem::path directory;
  double snapshot_interval = 0;
  double checkpoint_interval = 0;
  std::string restart_from;
};
OutputSettings read_output(dealii::ParameterHandler& prm, const CommandContext& context);

}  // namespace anode
