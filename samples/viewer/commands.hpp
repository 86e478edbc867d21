#pragma once
// The `sinew` command's subcommands. Each takes its arguments after the subcommand name,
// returns the exit code, and throws sinew::Error for bad input (main prints it, exits 2).
#include "../common/cli.hpp"

namespace sinew::viewer {

int compare_command(cli::Args& args);
int info_command(cli::Args& args);
int pose_command(cli::Args& args);

}  // namespace sinew::viewer
