#pragma once
// The `sinew` command's subcommands. Each takes its arguments after the subcommand name,
// returns the exit code, and throws sinew::Error for bad input (main prints it, exits 2).
#include "../common/cli.hpp"

namespace sinew::viewer {

int bake_command(cli::Args& args);
int cascades_command(cli::Args& args);
int compare_command(cli::Args& args);
int contact_sheet_command(cli::Args& args);
int info_command(cli::Args& args);
int pose_command(cli::Args& args);
int render_command(cli::Args& args);
int validate_command(cli::Args& args);
int view_command(cli::Args& args);

}  // namespace sinew::viewer
