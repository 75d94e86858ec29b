/* The command line's defaults and the model's: the option table writes its
 * defaults as text (for --help and the man page), the engine, the jobs and
 * cli_common_defaults use MODEL_DEFAULT_* and model_paper_params.  Parsing
 * an empty command line through the table must give exactly those values,
 * so the two cannot drift apart. */
#include <stddef.h>

#include "cli.h"
#include "model.h"
#include "testlib.h"

static int no_main(int argc, char **argv) { return argc > 0 && argv ? 0 : 1; }

static const struct cli_opt no_opts[] = {{0}};

static const struct cli_command probe = {
    .name = "probe",
    .summary = "test",
    .synopsis = "",
    .description = "",
    .opts = no_opts,
    .size = sizeof(struct cli_common),
    .common = CLI_COMMON_ALL,
    .common_off = 0,
    .main = no_main,
};

TEST(cli_table_defaults_are_the_model_defaults)
{
    char name[] = "probe";
    char *argv[] = {name, NULL};
    struct cli_common a, b;
    struct cli_parsed pr;
    REQUIRE(cli_parse(&probe, 1, argv, &a, &pr) == CLI_CONTINUE);
    cli_common_defaults(&b);
    struct model_params p = model_paper_params();
    CHECK(a.s0 == MODEL_DEFAULT_S0 && b.s0 == MODEL_DEFAULT_S0);
    CHECK(a.v0 == MODEL_DEFAULT_V0 && b.v0 == MODEL_DEFAULT_V0);
    CHECK(a.tau0 == MODEL_DEFAULT_TAU0 && b.tau0 == MODEL_DEFAULT_TAU0);
    CHECK(a.p.alpha == p.alpha && b.p.alpha == p.alpha);
    CHECK(a.p.beta == p.beta && a.p.gamma == p.gamma && a.p.r == p.r);
    CHECK(a.sigma == b.sigma && a.seed == b.seed);
}
