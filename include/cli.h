/* cli: the headless command line (src/cli/).
 *
 * EVERY SUBCOMMAND is one `struct cli_command` (its name, help text and a
 * table of `struct cli_opt`) and one `int cli_<name>_main(int argc, char
 * **argv)` with argv[0] = the subcommand name, returning the exit status:
 * 0 success, 1 a run-time failure (message on stderr), 2 bad input (exactly
 * one line on stderr naming the option, the value and what is allowed;
 * nothing on stdout), 128 + N when signal N ended the work.  Data goes to
 * stdout, messages to stderr.
 *
 * THE OPTION TABLE is the only place an option is described: cli_parse
 * parses argv with it, applies the defaults it lists (parsed with the same
 * rules as a value given by hand), checks ranges, and generates --help; the
 * man page (`rattle manpage`) and the shell completions (`rattle completion
 * bash|zsh`) are generated from the same tables, so they cannot drift.
 *
 * PORTING A COMMAND is mechanical:
 *
 *     struct orbit_args { struct cli_common c; long long impacts; int json; };
 *     static const struct cli_opt opts[] = {
 *         {"impacts", CLI_COUNT, offsetof(struct orbit_args, impacts), "N", "1000",
 *          "rows to print", .lo = 1, .hi = 1e9},
 *         {"json", CLI_FLAG, offsetof(struct orbit_args, json), 0, 0, "JSON output", .flags = 0},
 *         {0},
 *     };
 *     const struct cli_command cli_cmd_orbit = {
 *         .name = "orbit", .summary = "one trajectory, CSV per impact",
 *         .synopsis = "[options]", .description = "...", .opts = opts,
 *         .size = sizeof(struct orbit_args),
 *         .common = CLI_COMMON_ALL, .common_off = offsetof(struct orbit_args, c),
 *         .main = cli_orbit_main,
 *     };
 *     int cli_orbit_main(int argc, char **argv)
 *     {
 *         struct orbit_args a;
 *         struct cli_parsed pr;
 *         int rc = cli_parse(&cli_cmd_orbit, argc, argv, &a, &pr);
 *         if (rc != CLI_CONTINUE)
 *             return rc;             (0 after --help, 2 after a bad option)
 *         ... the work ...
 *         return cli_finish(cmd, 0);  (checks the final flush of stdout)
 *     }
 *
 * plus an `extern` line below and one line in the table cli_commands
 * (src/cli/commands.c).  `-h` and `--help` are added to every command.  An own
 * option named like a common one replaces it (basin's --v0 is a range).
 * Entries name their fields positionally up to .help and with designators
 * after it (at least one, e.g. `.flags = 0`, keeps -Wmissing-field-
 * initializers quiet).  Shared entries: CLI_OPT_THREADS, CLI_OPT_QUIET,
 * CLI_OPT_THEME.  A long command that writes files uses outfile.h between
 * cli_sig_hold and cli_sig_release, cancels its job through cli_sig_catch,
 * and reports progress with src/cli/cli_progress.h.
 *
 * COMMON OPTIONS (struct cli_common): --alpha --beta --gamma --r --sigma
 * --seed --s0 --v0 --tau0, defaults the paper's (alpha 1.985, beta 0.1,
 * gamma 0.1, r 0.95, sigma 0, seed 1, s0 -0.5, v0 0.5, tau0 1).
 */
#ifndef RATTLE_CLI_H
#define RATTLE_CLI_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "model.h"

#define RATTLE_VERSION "0.1.0"

struct cli_common {
    struct model_params p;
    double sigma;
    uint64_t seed;
    double s0, v0, tau0;
};

/* The paper's values listed above. */
void cli_common_defaults(struct cli_common *c);

/* ------------------------------------------------------------ the table */

enum cli_type {
    CLI_END = 0, /* terminates a table: {0} */
    CLI_FLAG,    /* int, set to 1; takes no value */
    CLI_REAL,    /* double in [lo, hi] (CLI_LO_OPEN / CLI_HI_OPEN make a bound strict) */
    CLI_COUNT,   /* long long, a whole number in [lo, hi] */
    CLI_U64,     /* uint64_t, 0 .. 2^64-1 */
    CLI_RANGE,   /* double[2] from "LO:HI", LO < HI, |LO|, |HI| <= hi */
    CLI_CHOICE,  /* int: the value of one of .choices */
    CLI_STRING,  /* const char *, the argument as given (checked by the command) */
    CLI_OUTPUT,  /* const char *, an output file ("-" = stdout): checked before the work */
    CLI_DIR,     /* const char *, an existing writable directory: checked at parse time */
    CLI_CUSTOM,  /* .parse(cmd, arg, dst) checks and stores; returns 0 or 2 (message printed) */
    CLI_REFUSE   /* not accepted by this command: exit 2 with .allowed as the reason */
};

enum {
    CLI_LO_OPEN = 1u << 0, /* lo is excluded */
    CLI_HI_OPEN = 1u << 1, /* hi is excluded */
    CLI_HIDDEN = 1u << 2,  /* not in --help, the man page or the completions */
    CLI_NO_STDOUT = 1u << 3 /* CLI_OUTPUT: "-" is refused */
};

struct cli_choice {
    const char *name;
    int value;
};

struct cli_opt {
    const char *name;      /* long name without "--" */
    enum cli_type type;
    size_t off;            /* offset of the value in the command's argument struct */
    const char *arg;       /* metavariable in help ("N", "LO:HI"); NULL for flags */
    const char *def;       /* default, applied as if given (NULL: the struct's zero value);
                            * shown in --help */
    const char *help;      /* one line */
    double lo, hi;         /* CLI_REAL, CLI_COUNT bounds; CLI_RANGE: |LO|, |HI| <= hi */
    unsigned flags;
    const char *allowed;   /* what is allowed, in words (messages, help); NULL: from lo, hi;
                            * CLI_REFUSE: the reason */
    const struct cli_choice *choices; /* CLI_CHOICE, terminated by {0} */
    int (*parse)(const char *cmd, const char *arg, void *dst); /* CLI_CUSTOM */
    const char *env;       /* environment variable read before argv (NULL: none) */
};

/* Options several commands share, parsed one way everywhere. */
extern const struct cli_choice cli_theme_choices[]; /* dark 0, light 1 */
extern const struct cli_choice cli_depth_choices[]; /* auto -1, 256, 8, none 0 (alias 0) */
#define CLI_OPT_THREADS(off)                                                              \
    {"threads", CLI_COUNT, (off), "N", "0", "worker threads (0 = one per core)", .lo = 0, \
     .hi = 256}
#define CLI_OPT_QUIET(off) {"quiet", CLI_FLAG, (off), 0, 0, "no progress on stderr", .flags = 0}
#define CLI_OPT_THEME(off, envvar)                                                        \
    {"theme", CLI_CHOICE, (off), "T", "dark", "colour theme (light: projectors)",         \
     .choices = cli_theme_choices, .env = (envvar)}

/* Which common options a command takes. */
enum {
    CLI_C_ALPHA = 1u << 0, CLI_C_BETA = 1u << 1, CLI_C_GAMMA = 1u << 2, CLI_C_R = 1u << 3,
    CLI_C_SIGMA = 1u << 4, CLI_C_SEED = 1u << 5, CLI_C_S0 = 1u << 6, CLI_C_V0 = 1u << 7,
    CLI_C_TAU0 = 1u << 8,
    CLI_COMMON_MODEL = CLI_C_ALPHA | CLI_C_BETA | CLI_C_GAMMA | CLI_C_R,
    CLI_COMMON_ALL = 0x1ff
};

struct cli_command {
    const char *name;
    const char *summary;     /* one line, for `rattle --help` and the man page */
    const char *synopsis;    /* after "rattle NAME ": "[--json] [options]" */
    const char *description; /* paragraphs, lines <= 78 columns, '\n' separated */
    const struct cli_opt *opts; /* own options, {0}-terminated (may be NULL) */
    size_t size;             /* sizeof the argument struct (cli_parse zeroes it first) */
    unsigned common;         /* CLI_C_* bits */
    size_t common_off;       /* offset of struct cli_common in the argument struct */
    int operands_max;        /* positional arguments allowed (0: none, -1: any) */
    const char *operands;    /* their name in help ("TILE...", "VIEW"); completion word */
    const char *notes;       /* text after the options (may be NULL) */
    const char *exit_status; /* "0 ok; 1 ...; 2 bad input." (NULL: the standard one) */
    const char *examples;    /* lines, each a command (may be NULL) */
    /* More text for --help and the man page, printed after the description
     * (lists that live elsewhere: the explorer's keys, the view names). */
    void (*more)(FILE *f);
    int (*main)(int argc, char **argv);
    unsigned hidden;         /* 1: not listed by `rattle --help` */
};

/* What cli_parse saw besides the values. */
#define CLI_MAX_OPTS 48
struct cli_parsed {
    char **operands;         /* positional arguments, in order (pointers into argv) */
    int noperands;
    const char *raw[CLI_MAX_OPTS]; /* own option i: its argument text as given (NULL: not
                                    * given; flags: "") */
    const char *craw[9];     /* common options, in the order alpha .. tau0 */
};

#define CLI_CONTINUE (-1)

/* Parses argv (argv[0] = the command name) into the argument struct args:
 * it is zeroed (cmd->size bytes), then gets every default (and environment
 * variable) of the table, then argv.
 * Returns CLI_CONTINUE when the command should run, 0 after printing --help
 * (checked write), 2 after printing a one-line message for bad input.
 * After the options: output paths (CLI_OUTPUT) are checked to be writable
 * and two output options naming the same file are refused. */
int cli_parse(const struct cli_command *cmd, int argc, char **argv, void *args,
              struct cli_parsed *pr);

/* 1 if the option `name` (own or common) was given on the command line. */
int cli_given(const struct cli_command *cmd, const struct cli_parsed *pr, const char *name);

/* --help of a command, from its table. */
void cli_usage(FILE *f, const struct cli_command *cmd);

/* Every command, NULL-terminated (src/main.c), for the dispatcher, the
 * top-level --help, the man page and the completions. */
extern const struct cli_command *const cli_commands[];
/* The explorer's command (rattle with no subcommand). */
extern const struct cli_command cli_cmd_explore;
/* The options of the common table, for the generators. */
extern const struct cli_opt cli_common_opts[];

/* The generators: `rattle manpage` (roff) and `rattle completion bash|zsh`. */
int cli_manpage_main(int argc, char **argv);
int cli_completion_main(int argc, char **argv);
void cli_top_usage(FILE *f);

/* ------------------------------------------------------ parse helpers */

/* Strict number parsing: the whole string must be a finite number (no
 * leading blanks, no trailing junk, no NaN/inf, no underflow to zero or a
 * subnormal) in the range; lo_open/hi_open make the bound exclusive.  On
 * failure prints "rattle CMD: --OPT 'ARG': WHAT (allowed: ALLOWED)" and
 * returns 2. */
int cli_parse_double(const char *cmd, const char *opt, const char *arg, double lo,
                     double hi, int lo_open, int hi_open, const char *allowed,
                     double *out);
int cli_parse_count(const char *cmd, const char *opt, const char *arg, long long min,
                    long long max, long long *out);
/* The same with the message's "allowed" text given (NULL: "MIN to MAX"),
 * for a count with more to it than its range. */
int cli_parse_count_allowed(const char *cmd, const char *opt, const char *arg, long long min,
                            long long max, const char *allowed, long long *out);
/* "LO:HI" with finite LO < HI and |LO|, |HI| <= lim (exit-2 message as above). */
int cli_parse_range(const char *cmd, const char *opt, const char *arg, double lim,
                    double *lo, double *hi);
int cli_parse_u64(const char *cmd, const char *opt, const char *arg, uint64_t *out);

/* The same rules without messages, for data read from files (tiles):
 * 0 and *out, or -1.  cli_num_count: a whole decimal number, no sign but
 * '-' for negatives, no blanks. */
int cli_num_real(const char *s, double *out);
int cli_num_count(const char *s, long long lo, long long hi, long long *out);
int cli_num_u64(const char *s, uint64_t *out);

/* Prints "rattle CMD: MESSAGE" on stderr; returns 2 (for `return cli_bad(...)`). */
int cli_bad(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Ends a command: flushes stdout; on a write error prints one line ("rattle
 * CMD: cannot write to stdout: No space left on device") and returns 1,
 * else returns status. */
int cli_finish(const char *cmd, int status);

/* ------------------------------------------------------------- JSON */

/* JSON writers used by every command: a double as the shortest text that
 * reads back as the same double (1.985, not 1.9850000000000001; null if
 * not finite), a quoted string with every control byte, '"' and '\\'
 * escaped, and the "params" object of c. */
void cli_json_double(FILE *f, double x);
/* The shortest round-trip text of a finite x into buf (32 bytes suffice). */
const char *cli_shortest(char *buf, size_t n, double x);
void cli_json_string(FILE *f, const char *s);
/* The model parameters as JSON members "alpha":..,"beta":..,"gamma":..,"r":..
 * (no braces), shortest round-trip numbers. */
void cli_json_model(FILE *f, const struct model_params *p);
void cli_json_params(FILE *f, const struct cli_common *c);

/* ----------------------------------------------------------- signals */

/* HUP, INT, TERM and QUIT, the signals a user sends to stop a command.
 * cli_sig_hold blocks them (while temporary files exist outside a
 * cancellable job, so none is left behind); cli_sig_catch installs a
 * handler that records the signal and calls cancel(ctx) (which must be
 * async-signal-safe), then unblocks; cli_sig_uncatch blocks them again,
 * restores the old handlers and returns the signal caught (0 if none);
 * cli_sig_release restores the mask of before cli_sig_hold, so a signal
 * held meanwhile acts now with its default action (on whole files). */
void cli_sig_hold(void);
void cli_sig_catch(void (*cancel)(void *ctx), void *ctx);
int cli_sig_uncatch(void);
void cli_sig_release(void);

/* The picture c to path in format fmt (an enum canvas_format), whole or
 * not at all, the stop signals held meanwhile (so no temporary is left);
 * 0, or 1 after the message "rattle CMD: OPT 'PATH': cannot write: ...". */
struct canvas;
int cli_write_picture(const char *cmd, const char *opt, const struct canvas *c, const char *path,
                      int fmt);

/* ------------------------------------------------------- subcommands */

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
int cli_safe_main(int argc, char **argv);
int cli_explore_main(int argc, char **argv); /* the ncurses explorer (no subcommand) */

extern const struct cli_command cli_cmd_orbit, cli_cmd_flow, cli_cmd_attractors,
    cli_cmd_lyap, cli_cmd_snapshot, cli_cmd_basin, cli_cmd_uncertainty, cli_cmd_merge,
    cli_cmd_hop, cli_cmd_bifurcation, cli_cmd_manpage, cli_cmd_completion, cli_cmd_continue,
    cli_cmd_saddle, cli_cmd_crisis, cli_cmd_safe;

/* `rattle hop --rare` (src/cli/hop_rare.c): escape rates by AMS (rare.h),
 * 3 doubles (rate, lo, hi) per sigma and attractor, row j at 3 j set->n
 * (caller frees); its JSON fields "escape_rate", "escape_rate_ci" and CSV
 * columns. */
struct attr_set;
double *cli_hop_rare(const struct attr_set *set, const struct model_params *p,
                     const double *sig, int nsig, double tol, int confirm, uint64_t seed,
                     int threads, int quiet);
void cli_hop_rare_json(FILE *f, const struct attr_set *set, const double *row);
void cli_hop_rare_csv(FILE *f, const struct attr_set *set, const double *row);
void cli_hop_rare_csv_header(FILE *f, const struct attr_set *set);

#endif
