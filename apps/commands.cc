// The registry of subcommands: adding one = one source file in apps/<name>/ + one line here.
#include "common/command.h"

namespace anode {

Command pour_command();
Command conduct_command();
Command vbd_command();
Command vbd_predict_command();
Command tilt_command();
Command repose_command();
Command calibrate_friction_command();
Command fit_burgers_command();
Command dsr_command();
Command loop_command();
Command loop_synth_command();
Command study_command();
Command shapes_generate_command();
Command shapes_convert_command();
Command voids_command();
Command compact_command();
Command penetrate_command();

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      pour_command(),
      conduct_command(),
      vbd_command(),
      vbd_predict_command(),
      tilt_command(),
      repose_command(),
      calibrate_friction_command(),
      fit_burgers_command(),
      dsr_command(),
      loop_command(),
      loop_synth_command(),
      study_command(),
      shapes_generate_command(),
      shapes_convert_command(),
      voids_command(),
      compact_command(),
      penetrate_command(),
  };
  return all;
}

}  // namespace anode
