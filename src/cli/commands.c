/* commands.c: the command table (tmux's cmd_table manner).  Every command's
 * options, help, man page entry and completion come from its struct
 * cli_command (cli.h); adding a command is one line here. */
#include <stdio.h>

#include "cli.h"

const struct cli_command *const cli_commands[] = {
    &cli_cmd_explore,     &cli_cmd_orbit,       &cli_cmd_flow,  &cli_cmd_attractors,
    &cli_cmd_lyap,        &cli_cmd_snapshot,    &cli_cmd_basin, &cli_cmd_uncertainty,
    &cli_cmd_merge,       &cli_cmd_hop,         &cli_cmd_bifurcation, &cli_cmd_continue,
    &cli_cmd_saddle,      &cli_cmd_crisis,      &cli_cmd_safe,
    &cli_cmd_manpage,     &cli_cmd_completion,  0,
};

void cli_top_usage(FILE *f)
{
    fprintf(f,
            "rattle %s: noise-induced basin hopping in Pfeiffer's gear-rattling model\n\n"
            "usage: rattle [explorer options]     start the explorer (see rattle explore --help)\n"
            "       rattle COMMAND [options]      run a headless command\n"
            "       rattle COMMAND --help         options of a command\n"
            "       rattle --version\n\n"
            "The explorer's options and every key: rattle explore --help.\n\ncommands:\n",
            RATTLE_VERSION);
    for (size_t i = 0; cli_commands[i]; i++)
        if (!cli_commands[i]->hidden)
            fprintf(f, "  %-12s %s\n", cli_commands[i]->name, cli_commands[i]->summary);
}

