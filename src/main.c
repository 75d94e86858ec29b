/* main.c: `rattle` with no subcommand starts the explorer; otherwise the
 * first word names a headless subcommand (table below). */
#include <stdio.h>
#include <string.h>

#include "cli.h"

struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
};

static const struct command commands[] = {
    {"explore", cli_explore_main, "the ncurses explorer (the default)"},
    {"orbit", cli_orbit_main, "one trajectory, CSV per impact"},
    {"flow", cli_flow_main, "the continuous-time path between impacts, CSV tau,s,v"},
    {"attractors", cli_attractors_main, "attractors, Floquet multipliers, basin fractions"},
    {"lyap", cli_lyap_main, "Lyapunov spectrum and the area identity"},
    {"snapshot", cli_snapshot_main, "render a view headless to .txt/.ans/.svg"},
    {"basin", cli_basin_main, "basin map on the section s = s0"},
    {"uncertainty", cli_uncertainty_main, "uncertainty exponent of the basin boundary"},
    {"merge", cli_merge_main, "join basin tiles into one map"},
    {"hop", cli_hop_main, "basin-hopping statistics against sigma"},
    {"bifurcation", cli_bifurcation_main, "bifurcation diagram: tau mod 2pi against alpha"},
    {"continue", cli_continue_main, "continuation of a periodic orbit: folds, doublings, grazing"},
    {"saddle", cli_saddle_main, "chaotic saddle: escape rate, exponents, Kantz-Grassberger dimension"},
    {"crisis", cli_crisis_main, "crisis parameter: the fold of an orbit and the lifetime law"},
};

static void usage(FILE *f)
{
    fprintf(f,
            "rattle %s: noise-induced basin hopping in Pfeiffer's gear-rattling model\n\n"
            "usage: rattle [explorer options]     start the explorer (see rattle explore --help)\n"
            "       rattle COMMAND [options]      run a headless command\n"
            "       rattle COMMAND --help         options of a command\n"
            "       rattle --version\n\n"
            "The explorer's options and every key: rattle explore --help.\n\ncommands:\n",
            RATTLE_VERSION);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-12s %s\n", commands[i].name, commands[i].summary);
}

int main(int argc, char **argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        usage(stdout);
        return 0;
    }
    if (argc >= 2 && !strcmp(argv[1], "--version")) {
        printf("rattle %s\n", RATTLE_VERSION);
        return 0;
    }
    if (argc < 2 || argv[1][0] == '-') {
        /* options only: the explorer, argv[0] stays the program */
        cli_getopt_reset();
        return cli_explore_main(argc, argv);
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name)) {
            cli_getopt_reset();
            return commands[i].run(argc - 1, argv + 1);
        }
    fprintf(stderr, "rattle: unknown command '%s' (see rattle --help)\n", argv[1]);
    return 2;
}
