/* test_tui_onset.c: the onset view's witness key (src/tui/views/onset.c).
 * After its jobs finished, `w` hands the loop a scripted noise sequence
 * (ui_state.script, sent with engine_script).  Checked here independently
 * of the view's code, on the sequence itself: the pair X -> Y the message
 * names leaves the attractor the engine's orbit is on; the sequence starts
 * on X's cycle, every flight has |alpha_eff / alpha - 1| <= the sigma_hop
 * the message names, and map_step driven by it, then continued without
 * noise, ends on Y (attr_classify_state of the attractors attr_find finds
 * at the same parameters).  The view runs its jobs here with a coarser
 * safe grid, only the AMS point at the current sigma and shorter sweep
 * runs (ui_onset_test_sizes): what is checked holds for the witness and the
 * bracket of any grid (the certificate itself, and the AMS rates, are
 * checked in test_safe.c and test_rare.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attr.h"
#include "canvas.h"
#include "engine.h"
#include "map.h"
#include "testlib.h"
#include "tui.h"
#include "tui_feed.h"
#include "tui_view.h"

#include "../../src/tui/views/onset_test_hook.h"

/* The safe job's finest grid here: a witness and a bracket (no
 * certificate closes at the paper's parameters below grid 8192) in a few
 * tenths of a CPU-second instead of the view's ~5 at grid 8192. */
#define ONSET_TEST_GRID 1024
/* and its sweep's runs: 5000 impacts instead of 50000 (the sweep's points
 * are drawn; what is checked here is the safe job's) */
#define ONSET_TEST_IMPACTS 5000

/* Not in the sanitizer trees: it runs the view's jobs to the end; the safe
 * and AMS code they run is under the sanitizers in test_safe.c and
 * test_rare.c, the view's own in tui_onset_jobs_only_while_shown and
 * tui_render_screens. */
#if !TEST_SANITIZED
TEST_THREADS(tui_onset_witness_key_scripts_the_way_out)
{
    struct engine_config cfg;
    engine_default_config(&cfg);
    cfg.sigma = 0.02;
    struct engine_view ev;
    engine_view_init(&ev, 1 << 14);
    const char *err = 0;
    uint64_t n = 3000;
    REQUIRE(ui_feed_run(&cfg, n, &ev, &err) == 0);
    /* the witness starts from the engine's current attractor: at sigma =
     * 0.02 the orbit spends part of its time in transients between hops,
     * so the run is extended until it is on one */
    while (ev.status.current_label < 0 && n < 20000) {
        n += 500;
        REQUIRE(ui_feed_run(&cfg, n, &ev, &err) == 0);
    }
    struct ui_state st;
    ui_state_init(&st, &cfg, 0);
    struct ui_theme th;
    ui_theme_init(&th, 0);
    int vi = ui_view_find("onset");
    REQUIRE(vi >= 0);
    const struct ui_view_def *v = ui_view_table[vi];
    struct view_ctx x;
    memset(&x, 0, sizeof x);
    x.ev = &ev;
    x.st = &st;
    x.theme = &th;
    x.mode = CANVAS_BRAILLE;
    x.threads = 2;
    x.focused = 1;
    x.state = v->create();
    ui_onset_test_sizes(x.state, ONSET_TEST_GRID, 0, ONSET_TEST_IMPACTS);
    const struct canvas_rect r = {0, 0, 100, 30};
    CHECK(v->handle_key(&x, 'x') == UI_PASS);
    v->update(&x, r);
    v->finish(&x);
    v->update(&x, r);
    /* the finished view is settled: drawing, updating and drawing again
     * gives the same cells (the view contract of test_tui_views.c) */
    struct canvas *ca = canvas_create(100, 30, CANVAS_BRAILLE), *cb = canvas_create(100, 30, CANVAS_BRAILLE);
    REQUIRE(ca && cb);
    v->draw(&x, ca, r);
    v->update(&x, r);
    v->draw(&x, cb, r);
    int differ = 0;
    for (int yy = 0; yy < 30; yy++)
        for (int xx = 0; xx < 100; xx++) {
            const struct canvas_cell *p = canvas_cell(ca, xx, yy), *q = canvas_cell(cb, xx, yy);
            differ += p->glyph != q->glyph || p->fg != q->fg || p->bg != q->bg || p->attr != q->attr;
        }
    CHECK_INT(differ, 0);
    CHECK_INT(v->busy(x.state), 0);
    canvas_free(ca);
    canvas_free(cb);
    REQUIRE(v->handle_key(&x, 'w') != UI_PASS);
    CHECK_MSG(st.script != NULL && st.script_n > 0, "no script: '%s'", st.message);
    REQUIRE(st.script != NULL && st.script_n > 0);
    double sigma_hop = 0;
    char hop_text[32] = "";
    const char *u = strstr(st.message, "|u| <= ");
    CHECK_MSG(u != NULL, "message '%s'", st.message);
    REQUIRE(u && sscanf(u + 7, "%lf", &sigma_hop) == 1 && sscanf(u + 7, "%31[^;]", hop_text) == 1);
    struct attr_set set;
    struct attr_config ac = attr_default_config();
    REQUIRE(attr_find(&cfg.p, &ac, &set) == 0);
    /* the pair out of the engine's current attractor, as the message names it */
    char from[8] = "", to[8] = "";
    REQUIRE(sscanf(st.message, "witness %7s -> %7[^:]", from, to) == 2);
    int cur = ev.status.current_label;
    REQUIRE(cur >= 0 && cur < ev.attrs.n);
    CHECK_MSG(!strcmp(from, ev.attrs.a[cur].label), "from %s, engine on %s", from,
              ev.attrs.a[cur].label);
    int A = attr_by_label(&set, from), B = attr_by_label(&set, to);
    REQUIRE(A >= 0 && B >= 0 && A != B);
    struct map_state s = st.script_start;
    CHECK_INT(attr_proximity(&set, &s, 1e-6), A);
    int bad = 0;
    for (int k = 0; k < st.script_n; k++) {
        /* sigma_hop printed with 3 digits: allow its rounding */
        bad += fabs(st.script[k] / cfg.p.alpha - 1) > sigma_hop * (1 + 5e-3);
        struct map_state y;
        struct map_step_info info;
        enum map_status ms = map_step(&cfg.p, st.script[k], &s, &y, &info);
        REQUIRE(ms == MAP_OK || ms == MAP_STUCK);
        s = y;
    }
    CHECK_INT(bad, 0);
    CHECK_INT(attr_classify_state(&set, &s, 20000, 0, 0, 0), B);
    /* both jobs ran to their end: leaving the view and coming back starts
     * neither again (the bracket is never computed twice) */
    CHECK_INT(v->jobs_started(x.state), 2);
    v->hide(&x);
    v->update(&x, r);
    CHECK_INT(v->jobs_started(x.state), 2);
    /* a sigma far enough away for a new range: new jobs, but the bracket
     * (which depends on alpha, beta, gamma, r only) is there in the very
     * first frame, long before a safe run could have ended (tenths of a
     * second at this grid): the sentence of a finished safe job for the
     * same pair, with the sigma_hop of the witness when no certificate
     * closed (the brute-force sentence the view shows until then names no
     * pair) */
    struct canvas *cs = canvas_create(100, 30, CANVAS_BRAILLE);
    REQUIRE(cs != NULL);
    ev.status.sigma *= 2;
    v->update(&x, r);
    CHECK_INT(v->jobs_started(x.state), 4);
    v->draw(&x, cs, r);
    int shown = 0;
    char row[4096], certified[64], open_bracket[128];
    snprintf(certified, sizeof certified, "%s -> %s: hopping impossible below σ = ", from, to);
    snprintf(open_bracket, sizeof open_bracket,
             "%s -> %s: no certificate closed (hopping possible above σ = %s)", from, to, hop_text);
    for (int yy = 0; yy < 30; yy++) {
        canvas_row_utf8(cs, yy, row, sizeof row);
        shown |= strstr(row, certified) != NULL || strstr(row, open_bracket) != NULL;
    }
    CHECK_MSG(shown, "the bracket is not shown at once after a new sigma range");
    canvas_free(cs);
    v->destroy(x.state);
    engine_view_free(&ev);
}
#endif

/* :witness FILE reads a `rattle orbit` CSV: row 0 the start, rows 1.. the
 * alpha_eff values; the file is written here with %.17g from known values,
 * which must come back bit for bit.  A file that is not the CSV is refused
 * with one message and no script. */
TEST(tui_onset_witness_prompt_reads_the_csv)
{
    struct engine_config cfg;
    engine_default_config(&cfg);
    struct ui_state st;
    ui_state_init(&st, &cfg, 0);
    struct model_params p = model_paper_params();
    struct map_state x = {.phase = 1.2345678901234567, .periods = 3, .s = 0, .v = 0.6789};
    double a[5] = {p.alpha * 1.001, p.alpha * 0.999, p.alpha, p.alpha * 1.0005, p.alpha * 0.9993};
    char path[] = "/tmp/rattle_wit_prompt_XXXXXX";
    int fd = mkstemp(path);
    REQUIRE(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fprintf(f, "n,tau,tau_mod,v,wall,alpha_eff,stuck\n");
    fprintf(f, "0,%.17g,%.17g,%.17g,0,%.17g,0\n", map_tau(&x), x.phase, x.v, p.alpha);
    struct map_state y = x;
    for (int k = 0; k < 5; k++) {
        struct map_state z;
        struct map_step_info info;
        REQUIRE(map_step(&p, a[k], &y, &z, &info) <= MAP_STUCK);
        fprintf(f, "%d,%.17g,%.17g,%.17g,%d,%.17g,0\n", k + 1, map_tau(&z), z.phase, z.v,
                map_wall_of(z.v), a[k]);
        y = z;
    }
    fclose(f);
    char line[128], err[256] = "";
    snprintf(line, sizeof line, "witness %s", path);
    CHECK_INT(ui_prompt_parse(&st, line, err, sizeof err), 0);
    REQUIRE(st.script != NULL);
    CHECK_INT(st.script_n, 5);
    CHECK(st.script_start.phase == x.phase && st.script_start.v == x.v && st.script_start.s == 0);
    CHECK_INT(st.script_start.periods, 3);
    for (int k = 0; k < 5; k++)
        CHECK(st.script[k] == a[k]);
    st.script = 0;
    /* not an orbit CSV */
    f = fopen(path, "w");
    fprintf(f, "x,y\n1,2\n");
    fclose(f);
    CHECK_INT(ui_prompt_parse(&st, line, err, sizeof err), -1);
    CHECK(strstr(err, ":witness") != NULL);
    CHECK(st.script == NULL);
    remove(path);
    CHECK_INT(ui_prompt_parse(&st, line, err, sizeof err), -1);
    CHECK(st.script == NULL);
}

/* The onset view's jobs (the sigma sweep and the safe + rare job) start
 * only when the view is drawn, counted by ui_jobs_started (the views'
 * jobs_started): drawing and finishing the time series or the dashboard
 * starts none, as a `rattle snapshot` of those does; drawing the onset
 * view starts both; leaving it cancels what runs (nothing is busy right
 * after, and finishing the jobs then starts none again); coming back
 * starts what the leave cancelled (the safe + rare job, and the sweep if
 * it had not ended yet). */
TEST_THREADS(tui_onset_jobs_only_while_shown)
{
    struct engine_config cfg;
    engine_default_config(&cfg);
    cfg.sigma = 0.01;
    cfg.paused = 1;
    struct engine_view ev;
    engine_view_init(&ev, 1 << 14);
    const char *err = 0;
    REQUIRE(ui_feed_run(&cfg, 2000, &ev, &err) == 0);
    struct ui_options uo;
    ui_options_default(&uo);
    uo.threads = 1;
    struct ui *u = ui_create(&cfg, &uo, CANVAS_BRAILLE, CANVAS_DEPTH_256, &ev);
    REQUIRE(u != NULL);
    struct canvas *c = canvas_create(120, 36, CANVAS_BRAILLE);
    REQUIRE(c != NULL);
    REQUIRE(ui_select(u, "timeseries") == 0);
    ui_render(u, c, 120, 36);
    ui_finish_jobs(u);
    ui_render(u, c, 120, 36);
    CHECK_INT(ui_jobs_started(u), 0);
    REQUIRE(ui_select(u, "dashboard") == 0);
    ui_render(u, c, 160, 48);
    ui_finish_jobs(u);
    CHECK_INT(ui_jobs_started(u), 0);
    REQUIRE(ui_select(u, "onset") == 0);
    ui_render(u, c, 120, 36);
    CHECK_INT(ui_jobs_started(u), 2);
    REQUIRE(ui_select(u, "timeseries") == 0);
    ui_render(u, c, 120, 36);
    CHECK_INT(ui_busy(u), 0);
    ui_finish_jobs(u);
    CHECK_INT(ui_jobs_started(u), 2);
    REQUIRE(ui_select(u, "onset") == 0);
    ui_render(u, c, 120, 36);
    int n = ui_jobs_started(u);
    CHECK_MSG(n == 3 || n == 4, "%d jobs started after coming back", n);
    canvas_free(c);
    ui_free(u); /* cancels and joins */
    engine_view_free(&ev);
}
