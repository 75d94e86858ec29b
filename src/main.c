/* main.c: `rattle` with no subcommand starts the explorer; otherwise the
 * first word names a headless subcommand of the table cli_commands
 * (src/cli/commands.c, tmux's cmd_table manner). */
#include <stdio.h>
#include <string.h>

#include "cli.h"

int main(int argc, char **argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        cli_top_usage(stdout);
        return cli_finish(0, 0);
    }
    if (argc >= 2 && !strcmp(argv[1], "--version")) {
        printf("rattle %s\n", RATTLE_VERSION);
        return cli_finish(0, 0);
    }
    if (argc < 2 || argv[1][0] == '-') /* options only: the explorer */
        return cli_explore_main(argc, argv);
    for (size_t i = 0; cli_commands[i]; i++)
        if (!strcmp(argv[1], cli_commands[i]->name))
            return cli_commands[i]->main(argc - 1, argv + 1);
    fprintf(stderr, "rattle: unknown command '%s' (see rattle --help)\n", argv[1]);
    return 2;
}
