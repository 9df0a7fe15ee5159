#pragma once

// The run file of a commissioning command (identify, verify): what both read and refuse the
// same way before their runs.

#include <string>

#include "commands.h"
#include "output_file.h"
#include "seactl/config/run_config.h"

namespace seactl::apps {

/// Loads --config into `rc` and prints its warnings; refuses a bad file (naming the file and
/// the key), a rotary joint's run unless `rotary_built` (`what`'s command is the SRPAR's only,
/// so far) and an --out that is one of the files the run reads or a file of another kind.
/// Returns kExitOk or the refusal's exit code.
inline int load_srpar_commissioning_run(const Args& args, const char* what, const OutputKind& kind,
                                        config::RunConfig& rc, bool rotary_built = false) {
  try {
    rc = config::load_run_config(args.config);
    print_config_warnings(rc);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, e.file(), e.key_path(), args.json);
  }
  if (!rc.srpar && !rotary_built) {
    return bad_input(args.config + ": the rotary joint's " + what +
                     " is not built yet (an SRPAR run file)");
  }
  return check_output_file(args.out, rc.input_files, kind);
}

}  // namespace seactl::apps
