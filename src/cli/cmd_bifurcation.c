/* cmd_bifurcation.c: placeholder until the subcommand is written. */
#include "cli.h"

int cli_bifurcation_main(int argc, char **argv)
{
    (void)argc;
    return cli_bad(argv[0], "not built yet");
}
