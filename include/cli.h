/* cli: shared pieces of the headless command line (src/cli/).
 *
 * Every subcommand is `int cli_<name>_main(int argc, char **argv)` with
 * argv[0] = the subcommand name, returning the exit status: 0 success,
 * 1 a run-time failure (message on stderr), 2 bad input (exactly one line
 * on stderr naming the option, the value and what is allowed; nothing on
 * stdout).  Data goes to stdout, messages to stderr.
 *
 * Common options (all subcommands that run the model): --alpha --beta
 * --gamma --r --sigma --seed --s0 --v0 --tau0, defaults the paper's
 * (alpha 1.985, beta 0.1, gamma 0.1, r 0.95, sigma 0, seed 1, s0 -0.5,
 * v0 0.5, tau0 1).  Use CLI_COMMON_LONGOPTS in the getopt_long table and
 * pass every option to cli_common_option first.
 */
#ifndef RATTLE_CLI_H
#define RATTLE_CLI_H

#include <getopt.h>
#include <stdint.h>
#include <stdio.h>

#include "model.h"

#define RATTLE_VERSION "0.1.0"

/* getopt_long codes of the common options (above any short option char) */
enum {
    CLI_OPT_ALPHA = 1000, CLI_OPT_BETA, CLI_OPT_GAMMA, CLI_OPT_R, CLI_OPT_SIGMA,
    CLI_OPT_SEED, CLI_OPT_S0, CLI_OPT_V0, CLI_OPT_TAU0,
    CLI_OPT_FIRST_FREE = 1100 /* subcommands number their own options from here */
};

#define CLI_COMMON_LONGOPTS                                   \
    {"alpha", required_argument, 0, CLI_OPT_ALPHA},           \
    {"beta", required_argument, 0, CLI_OPT_BETA},             \
    {"gamma", required_argument, 0, CLI_OPT_GAMMA},           \
    {"r", required_argument, 0, CLI_OPT_R},                   \
    {"sigma", required_argument, 0, CLI_OPT_SIGMA},           \
    {"seed", required_argument, 0, CLI_OPT_SEED},             \
    {"s0", required_argument, 0, CLI_OPT_S0},                 \
    {"v0", required_argument, 0, CLI_OPT_V0},                 \
    {"tau0", required_argument, 0, CLI_OPT_TAU0}

/* The text describing the common options, for --help screens. */
#define CLI_COMMON_HELP                                                        \
    "Model options (defaults: the paper's):\n"                                 \
    "  --alpha A   driving amplitude (1.985), 0 .. 1e6\n"                       \
    "  --beta B    damping (0.1), > 0\n"                                       \
    "  --gamma G   oil-splash torque (0.1), -1e6 .. 1e6\n"                     \
    "  --r R       restitution (0.95), 0 < r < 1\n"                            \
    "  --sigma S   parametric noise level (0), 0 <= sigma < 1\n"               \
    "  --seed N    noise seed (1), 0 .. 2^64-1\n"                              \
    "  --s0 S      initial position (-0.5), -1 <= s0 <= 0\n"                   \
    "  --v0 V      initial velocity (0.5), -1e6 .. 1e6\n"                      \
    "  --tau0 T    initial phase (1.0), -1e9 .. 1e9\n"

struct cli_common {
    struct model_params p;
    double sigma;
    uint64_t seed;
    double s0, v0, tau0;
};

void cli_common_defaults(struct cli_common *c);

/* Handles a common option: 1 if opt was one (value stored), 0 if opt is not
 * a common option, 2 if the value is bad (the one-line message printed). */
int cli_common_option(const char *cmd, struct cli_common *c, int opt, const char *arg);

/* Strict number parsing: the whole string must be a finite number (no
 * trailing junk, no NaN/inf) in the range; lo_open/hi_open make the bound
 * exclusive.  On failure prints "rattle CMD: --OPT 'ARG': WHAT" and returns 2;
 * `allowed` describes the range in words. */
int cli_parse_double(const char *cmd, const char *opt, const char *arg, double lo,
                     double hi, int lo_open, int hi_open, const char *allowed,
                     double *out);
int cli_parse_count(const char *cmd, const char *opt, const char *arg, long long min,
                    long long max, long long *out);
/* "LO:HI" with finite LO < HI and |LO|, |HI| <= lim (exit-2 message as above). */
int cli_parse_range(const char *cmd, const char *opt, const char *arg, double lim,
                    double *lo, double *hi);
int cli_parse_u64(const char *cmd, const char *opt, const char *arg, uint64_t *out);

/* Prints "rattle CMD: MESSAGE" on stderr; returns 2 (for `return cli_bad(...)`). */
int cli_bad(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Standard handling of getopt_long's '?' and ':' and of stray arguments:
 * prints the one-line message and returns 2. */
int cli_unknown_option(const char *cmd, int argc, char **argv);
int cli_stray_argument(const char *cmd, const char *arg);

/* JSON helpers: a double with 17 significant digits (null if not finite),
 * a quoted string with escapes, and the "params" object of c. */
void cli_json_double(FILE *f, double x);
void cli_json_string(FILE *f, const char *s);
void cli_json_params(FILE *f, const struct cli_common *c);

/* Resets getopt for a new parse (the dispatcher may parse twice). */
void cli_getopt_reset(void);

/* The subcommands.  Each prints its --help. */
int cli_orbit_main(int argc, char **argv);
int cli_flow_main(int argc, char **argv);
int cli_attractors_main(int argc, char **argv);
int cli_lyap_main(int argc, char **argv);
int cli_snapshot_main(int argc, char **argv);
int cli_basin_main(int argc, char **argv);
int cli_uncertainty_main(int argc, char **argv);
int cli_merge_main(int argc, char **argv);
int cli_hop_main(int argc, char **argv);
int cli_bifurcation_main(int argc, char **argv);
int cli_continue_main(int argc, char **argv);
int cli_saddle_main(int argc, char **argv);
int cli_crisis_main(int argc, char **argv);
int cli_explore_main(int argc, char **argv); /* the ncurses explorer (no subcommand) */

#endif
