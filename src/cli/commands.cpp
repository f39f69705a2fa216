// The one list of railquake's commands, in the order `railquake --help` shows them.
#include "command_registry.h"

namespace railquake::cli {

void register_commands(CommandRegistry& r) {
  register_run_command(r);
  register_shake_table_command(r);
  register_motion_command(r);
  register_structure_commands(r);
  register_fit_command(r);
  register_coupled_command(r);
  register_study_commands(r);
  register_risk_command(r);
}

}  // namespace railquake::cli
