/* basin_files.c: basin maps to files (Netpbm images, CSV, JSON, tile
 * files) and back; formats in basin_files.h. */
#include "basin_files.h"

#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "xalloc.h"

/* ---- colours ------------------------------------------------------------
 * Grey levels: A white, B black (the paper's two-basin picture), further
 * attractors spread over the middle greys; the non-attractor codes take
 * levels not used by the first eight attractors. */
static const unsigned char attr_grey[ATTR_MAX] = {255, 0,   170, 85,  212, 42,  128, 234,
                                                  21,  149, 106, 191, 64,  245, 10,  117};
#define GREY_OTHER 180
#define GREY_CHAOS 96
#define GREY_UNRESOLVED 138
#define GREY_FAILED 53

/* Colours: A red, B blue, C green, D amber, E purple, F cyan, G..: more;
 * other grey, chaotic white, unresolved black, failed magenta. */
static const unsigned char attr_rgb[ATTR_MAX][3] = {
    {214, 48, 39},  {36, 94, 196},  {44, 160, 60},  {240, 176, 30}, {142, 68, 173}, {26, 178, 190},
    {140, 86, 60},  {232, 120, 180}, {120, 120, 20}, {20, 60, 90},  {250, 128, 114}, {0, 128, 128},
    {128, 0, 0},    {100, 149, 237}, {189, 183, 107}, {75, 0, 130}};

int basin_code_grey(int code)
{
    if (code >= 0 && code < ATTR_MAX)
        return attr_grey[code];
    switch (code) {
    case ATTR_NEW_CYCLE: return GREY_OTHER;
    case ATTR_CHAOS: return GREY_CHAOS;
    case ATTR_UNRESOLVED: return GREY_UNRESOLVED;
    default: return GREY_FAILED;
    }
}

void basin_code_rgb(int code, unsigned char rgb[3])
{
    static const unsigned char other[3] = {128, 128, 128}, chaos[3] = {255, 255, 255},
                               unres[3] = {0, 0, 0}, failed[3] = {255, 0, 255};
    const unsigned char *c = failed;
    if (code >= 0 && code < ATTR_MAX)
        c = attr_rgb[code];
    else if (code == ATTR_NEW_CYCLE)
        c = other;
    else if (code == ATTR_CHAOS)
        c = chaos;
    else if (code == ATTR_UNRESOLVED)
        c = unres;
    memcpy(rgb, c, 3);
}

/* ---- images and CSV ------------------------------------------------------ */

static int write_netpbm(FILE *f, const struct basin_map *m, int colour)
{
    int W = m->spec.width, H = m->rows;
    if (fprintf(f, "P%c\n%d %d\n255\n", colour ? '6' : '5', W, H) < 0)
        return -1;
    size_t bpp = colour ? 3 : 1;
    unsigned char *line = xmalloc((size_t)W * bpp);
    for (int y = 0; y < H; y++) {
        const int8_t *row = m->code + (size_t)(H - 1 - y) * (size_t)W; /* top = highest tau0 */
        for (int x = 0; x < W; x++) {
            if (colour)
                basin_code_rgb(row[x], line + 3 * (size_t)x);
            else
                line[x] = (unsigned char)basin_code_grey(row[x]);
        }
        if (fwrite(line, bpp, (size_t)W, f) != (size_t)W) {
            free(line);
            return -1;
        }
    }
    free(line);
    return ferror(f) ? -1 : 0;
}

int basin_write_pgm(FILE *f, const struct basin_map *m) { return write_netpbm(f, m, 0); }
int basin_write_ppm(FILE *f, const struct basin_map *m) { return write_netpbm(f, m, 1); }

int basin_write_csv(FILE *f, const struct basin_map *m)
{
    int W = m->spec.width;
    if (fputs("v0,tau0,label,impacts\n", f) < 0)
        return -1;
    for (int jr = 0; jr < m->rows; jr++) {
        double tau0 = basin_cell_tau0(&m->spec, m->row0 + jr);
        for (int i = 0; i < W; i++) {
            size_t c = (size_t)jr * (size_t)W + (size_t)i;
            if (fprintf(f, "%.17g,%.17g,%s,%" PRId32 "\n", basin_cell_v0(&m->spec, i), tau0,
                        basin_code_name(&m->meta, m->code[c]), m->impacts[c]) < 0)
                return -1;
        }
    }
    return ferror(f) ? -1 : 0;
}

/* ---- tile files ------------------------------------------------------------ */

#define TILE_MAGIC "rattle-basin-tile 1"

/* The header lines shared by all tiles of one grid. */
static void tile_common_header(FILE *f, const struct basin_map *m)
{
    const struct basin_spec *s = &m->spec;
    const struct basin_meta *t = &m->meta;
    fprintf(f, "%s\n", TILE_MAGIC);
    fprintf(f, "alpha %.17g\nbeta %.17g\ngamma %.17g\nr %.17g\n", t->p.alpha, t->p.beta,
            t->p.gamma, t->p.r);
    fprintf(f, "width %d\nheight %d\n", s->width, s->height);
    fprintf(f, "v0 %.17g %.17g\ntau0 %.17g %.17g\ns0 %.17g\n", s->v0_lo, s->v0_hi, s->tau0_lo,
            s->tau0_hi, s->s0);
    fprintf(f, "max_impacts %d\nattr_samples %d\nattr_seed %" PRIu64 "\n", s->max_impacts,
            t->attr_samples, t->attr_seed);
    fprintf(f, "attractors %d\n", t->nattr);
    for (int k = 0; k < t->nattr; k++)
        fprintf(f, "attractor %s %s\n", t->attr_label[k], t->attr_id[k]);
}

int basin_tile_write(FILE *f, const struct basin_map *m, int k, int n)
{
    tile_common_header(f, m);
    fprintf(f, "tile %d %d\nrows %d %d\nseconds %.17g\ncells\n", k, n, m->row0, m->rows,
            m->seconds);
    int W = m->spec.width;
    for (int jr = 0; jr < m->rows; jr++) {
        for (int i = 0; i < W; i++) {
            size_t c = (size_t)jr * (size_t)W + (size_t)i;
            if (fprintf(f, "%s%d:%" PRId32, i ? " " : "", m->code[c], m->impacts[c]) < 0)
                return -1;
        }
        if (fputc('\n', f) == EOF)
            return -1;
    }
    if (fputs("end\n", f) < 0)
        return -1;
    return ferror(f) ? -1 : 0;
}

/* Reads one line (without its newline) into buf; 0, or -1 at EOF / too long. */
static int read_line(FILE *f, char *buf, size_t n)
{
    if (!fgets(buf, (int)n, f))
        return -1;
    size_t len = strlen(buf);
    if (len == 0 || buf[len - 1] != '\n')
        return -1;
    buf[len - 1] = 0;
    return 0;
}

static int tile_fail(char *err, size_t n, const char *what, int line)
{
    snprintf(err, n, "%s (line %d)", what, line);
    return -1;
}

/* The command line's rule for a model parameter (cli_common_opts). */
static int common_rule(const char *name, const char *s, double *out)
{
    for (const struct cli_opt *o = cli_common_opts; o->name; o++) {
        if (strcmp(o->name, name))
            continue;
        double x;
        if (cli_num_real(s, &x) != 0)
            return -1;
        int lo_ok = (o->flags & CLI_LO_OPEN) ? x > o->lo : x >= o->lo;
        int hi_ok = (o->flags & CLI_HI_OPEN) ? x < o->hi : x <= o->hi;
        if (!lo_ok || !hi_ok)
            return -1;
        *out = x;
        return 0;
    }
    return -1;
}

static int int_rule(const char *s, long long lo, long long hi, int *out)
{
    long long x;
    if (cli_num_count(s, lo, hi, &x) != 0)
        return -1;
    *out = (int)x;
    return 0;
}

/* LO HI with |x| <= lim and LO < HI, as --v0 LO:HI / --tau0 LO:HI. */
static int range_rule(const char *a, const char *b, double lim, double *lo, double *hi)
{
    if (cli_num_real(a, lo) != 0 || cli_num_real(b, hi) != 0)
        return -1;
    return fabs(*lo) <= lim && fabs(*hi) <= lim && *lo < *hi ? 0 : -1;
}

/* Labels as attr_find writes them: A, B, ... Z, then AA, AB ... */
static int label_ok(const char *s, int index)
{
    char want[4];
    if (index < 26)
        snprintf(want, sizeof want, "%c", 'A' + index);
    else
        snprintf(want, sizeof want, "%c%c", 'A' + index / 26 - 1, 'A' + index % 26);
    return strcmp(s, want) == 0;
}

/* Ids as basin_meta_from_set writes them: "q=.. m=.. v=.. phase=.. s=..",
 * numbers only. */
static int id_ok(const char *s)
{
    if (strncmp(s, "q=", 2) != 0)
        return 0;
    for (; *s; s++)
        if (!strchr("0123456789qmvphasein=.+- ", *s))
            return 0;
    return 1;
}

/* One "CODE:IMPACTS" token ending at sep; advances *p. */
static int cell_token(const char **p, int sep, int nattr, int8_t *code, int32_t *imp)
{
    const char *s = *p;
    char tok[32];
    const char *colon = strchr(s, ':');
    if (!colon || (size_t)(colon - s) >= sizeof tok)
        return -1;
    memcpy(tok, s, (size_t)(colon - s));
    tok[colon - s] = 0;
    long long c, n;
    if (cli_num_count(tok, ATTR_FAILED, nattr - 1, &c) != 0)
        return cli_num_count(tok, LLONG_MIN, LLONG_MAX, &c) == 0 ? -2 : -1;
    const char *t = colon + 1;
    const char *e = t;
    while (*e >= '0' && *e <= '9')
        e++;
    if (e == t || (size_t)(e - t) >= sizeof tok || *e != sep)
        return -1;
    memcpy(tok, t, (size_t)(e - t));
    tok[e - t] = 0;
    if (cli_num_count(tok, 0, INT32_MAX, &n) != 0)
        return -2;
    *code = (int8_t)c;
    *imp = (int32_t)n;
    *p = e + 1;
    return 0;
}

/* 1 if line is exactly "key a" or "key a b" with single spaces (as written). */
static int single_spaced(const char *line, const char *key, const char *a, const char *b)
{
    size_t kl = strlen(key), al = strlen(a);
    if (strncmp(line, key, kl) || line[kl] != ' ' || strncmp(line + kl + 1, a, al))
        return 0;
    const char *rest = line + kl + 1 + al;
    if (!b)
        return *rest == 0;
    return rest[0] == ' ' && !strcmp(rest + 1, b);
}

/* The header up to "cells" (tile_read below): 0, or -1 with err. */
static int tile_header(FILE *f, struct basin_map *m, int *k, int *n, int *line, char *err,
                       size_t errlen)
{
    char buf[512], key[32], a[160], b[160], extra[8];
    struct basin_spec *s = &m->spec;
    struct basin_meta *t = &m->meta;
    int nf = 0;
#define NEXT(want, fields)                                                                 \
    do {                                                                                   \
        ++*line;                                                                           \
        if (read_line(f, buf, sizeof buf) != 0)                                            \
            return tile_fail(err, errlen, "truncated or overlong header", *line);          \
        a[0] = b[0] = 0;                                                                   \
        nf = sscanf(buf, "%31s %159s %159s %7s", key, a, b, extra);                        \
        if (strcmp(key, want) != 0 || nf < 1)                                              \
            return tile_fail(err, errlen, "expected '" want " ...'", *line);               \
        if ((fields) >= 0 && nf != (fields) + 1)                                           \
            return tile_fail(err, errlen, "wrong number of values after '" want "'", *line); \
        if ((fields) >= 0 && !single_spaced(buf, key, a, (fields) > 1 ? b : 0))            \
            return tile_fail(err, errlen, "blanks other than one space after '" want "'",    \
                             *line);                                                       \
    } while (0)
#define BAD(what) return tile_fail(err, errlen, what, *line)
    ++*line;
    if (read_line(f, buf, sizeof buf) != 0 || strcmp(buf, TILE_MAGIC) != 0)
        BAD("not a rattle basin tile (first line is not '" TILE_MAGIC "')");
    NEXT("alpha", 1);
    if (common_rule("alpha", a, &t->p.alpha)) BAD("bad alpha (allowed as --alpha)");
    NEXT("beta", 1);
    if (common_rule("beta", a, &t->p.beta)) BAD("bad beta (allowed as --beta)");
    NEXT("gamma", 1);
    if (common_rule("gamma", a, &t->p.gamma)) BAD("bad gamma (allowed as --gamma)");
    NEXT("r", 1);
    if (common_rule("r", a, &t->p.r)) BAD("bad r (allowed as --r)");
    const char *why = 0;
    if (model_params_check(&t->p, &why) != 0)
        BAD(why ? why : "bad parameters");
    NEXT("width", 1);
    if (int_rule(a, 1, BASIN_MAX_SIDE, &s->width)) BAD("bad width (allowed as --width)");
    NEXT("height", 1);
    if (int_rule(a, 1, BASIN_MAX_SIDE, &s->height)) BAD("bad height (allowed as --height)");
    NEXT("v0", 2);
    if (range_rule(a, b, 1e6, &s->v0_lo, &s->v0_hi)) BAD("bad v0 range (allowed as --v0)");
    NEXT("tau0", 2);
    if (range_rule(a, b, 1e9, &s->tau0_lo, &s->tau0_hi)) BAD("bad tau0 range (allowed as --tau0)");
    NEXT("s0", 1);
    if (common_rule("s0", a, &s->s0)) BAD("bad s0 (allowed as --s0)");
    NEXT("max_impacts", 1);
    if (int_rule(a, 1, BASIN_MAX_IMPACTS, &s->max_impacts))
        BAD("bad max_impacts (allowed as --max-impacts)");
    NEXT("attr_samples", 1);
    if (int_rule(a, 1, BASIN_MAX_ATTR_SAMPLES, &t->attr_samples))
        BAD("bad attr_samples (allowed as --attr-samples)");
    NEXT("attr_seed", 1);
    if (cli_num_u64(a, &t->attr_seed)) BAD("bad attr_seed (allowed as --seed)");
    if (basin_spec_check(s, &why) != 0)
        BAD(why);
    NEXT("attractors", 1);
    if (int_rule(a, 0, ATTR_MAX, &t->nattr)) BAD("bad attractor count");
    for (int q = 0; q < t->nattr; q++) {
        NEXT("attractor", -1);
        if (nf < 3 || !label_ok(a, q))
            BAD("bad attractor label (allowed: A, B, ... in order)");
        size_t ll = strlen(a), kl = strlen("attractor ");
        if (strncmp(buf + kl, a, ll) != 0 || buf[kl + ll] != ' ')
            BAD("bad attractor line (allowed: 'attractor LABEL ID', single spaces)");
        snprintf(t->attr_label[q], sizeof t->attr_label[0], "%.*s",
                 (int)sizeof t->attr_label[0] - 1, a);
        const char *id = buf + kl + ll + 1;
        if (strlen(id) >= sizeof t->attr_id[0] || !id_ok(id))
            BAD("bad attractor id");
        snprintf(t->attr_id[q], sizeof t->attr_id[0], "%s", id);
    }
    NEXT("tile", 2);
    if (int_rule(a, 1, s->height, k) || int_rule(b, 1, s->height, n) || *k > *n)
        BAD("bad tile K N (allowed: 1 <= K <= N <= height)");
    int row0, rows;
    if (basin_tile_rows(s->height, *k, *n, &row0, &rows) != 0)
        BAD("bad tile K N");
    NEXT("rows", 2);
    if (int_rule(a, 0, s->height, &m->row0) || int_rule(b, 0, s->height, &m->rows) ||
        m->row0 != row0 || m->rows != rows)
        BAD("rows do not match tile K of N");
    NEXT("seconds", 1);
    if (cli_num_real(a, &m->seconds) || m->seconds < 0) BAD("bad seconds");
    ++*line;
    if (read_line(f, buf, sizeof buf) != 0 || strcmp(buf, "cells") != 0)
        BAD("expected 'cells'");
#undef NEXT
#undef BAD
    return 0;
}

/* The cells are read into arrays grown as rows arrive, so a header that
 * claims a huge grid costs memory only for the rows the file really has. */
int basin_tile_read(FILE *f, struct basin_map *m, int *k, int *n, char *err, size_t errlen)
{
    int line = 0;
    struct basin_map h;
    memset(&h, 0, sizeof h);
    memset(m, 0, sizeof *m);
    if (tile_header(f, &h, k, n, &line, err, errlen) != 0)
        return -1;
    size_t W = (size_t)h.spec.width;
    int cap = 0;
    int8_t *code = 0;
    int32_t *imp = 0;
    char *buf = 0;
    size_t bufcap = 0;
    const char *why = 0;
    for (int jr = 0; jr < h.rows && !why; jr++) {
        line++;
        if (jr == cap) {
            cap = cap ? (cap > h.rows / 2 ? h.rows : 2 * cap) : (h.rows < 16 ? h.rows : 16);
            code = xrealloc(code, (size_t)cap * W);
            imp = xrealloc(imp, (size_t)cap * W * sizeof *imp);
        }
        ssize_t len = getline(&buf, &bufcap, f);
        const char *p = buf;
        int ok = len > 0 && buf[len - 1] == '\n' && (size_t)len == strlen(buf), rc = 0;
        for (size_t i = 0; ok && i < W; i++) {
            size_t c = (size_t)jr * W + i;
            rc = cell_token(&p, i + 1 < W ? ' ' : '\n', h.meta.nattr, &code[c], &imp[c]);
            ok = rc == 0;
        }
        if (!ok || *p)
            why = rc == -2 ? "cell value out of range (allowed: codes -4 .. attractors-1, "
                             "impacts 0 .. 2147483647)"
                           : "bad or missing cell";
    }
    free(buf);
    char tail[8];
    if (!why) {
        line++;
        if (read_line(f, tail, sizeof tail) != 0 || strcmp(tail, "end") != 0 || fgetc(f) != EOF)
            why = "expected 'end' and the end of the file";
    }
    if (why) {
        free(code);
        free(imp);
        return tile_fail(err, errlen, why, line);
    }
    *m = h;
    m->code = code ? code : xmalloc(1);
    m->impacts = imp ? imp : xmalloc(sizeof *imp);
    return 0;
}

/* ---- the outputs of a map ---------------------------------------------------- */

int basin_image_format(const char *path)
{
    size_t n = strlen(path);
    if (n < 5 || path[n - 5] == '/')
        return -1;
    const char *e = path + n - 4;
    if (strcasecmp(e, ".pgm") == 0)
        return 1;
    if (strcasecmp(e, ".ppm") == 0)
        return 2;
    return -1;
}

int basin_write_json(FILE *f, const struct basin_map *m, int box)
{
    const struct basin_spec *s = &m->spec;
    const struct basin_meta *t = &m->meta;
    struct basin_counts c;
    basin_map_count(m, &c);
    double sb = (double)NAN, sbb = (double)NAN;
    if (m->row0 == 0 && m->rows == s->height)
        basin_entropy(m->code, s->width, s->height, box, &sb, &sbb);
    double n = c.cells ? (double)c.cells : 1;
    fputs("{\"params\":{", f);
    cli_json_model(f, &t->p);
    fprintf(f, ",\"max_impacts\":%d,\"attr_samples\":%d,\"attr_seed\":%" PRIu64 "}", s->max_impacts,
            t->attr_samples, t->attr_seed);
    fprintf(f, ",\"grid\":{\"width\":%d,\"height\":%d,\"v0\":[", s->width, s->height);
    cli_json_double(f, s->v0_lo);
    fputc(',', f);
    cli_json_double(f, s->v0_hi);
    fputs("],\"tau0\":[", f);
    cli_json_double(f, s->tau0_lo);
    fputc(',', f);
    cli_json_double(f, s->tau0_hi);
    fputs("],\"s0\":", f);
    cli_json_double(f, s->s0);
    fputs("},\"fractions\":{", f);
    for (int k = 0; k < t->nattr; k++) {
        cli_json_string(f, t->attr_label[k]);
        fputc(':', f);
        cli_json_double(f, (double)c.attr[k] / n);
        fputc(',', f);
    }
    if (c.other) {
        fputs("\"other\":", f);
        cli_json_double(f, (double)c.other / n);
        fputc(',', f);
    }
    if (c.chaotic) {
        fputs("\"chaotic\":", f);
        cli_json_double(f, (double)c.chaotic / n);
        fputc(',', f);
    }
    if (c.failed) {
        fputs("\"failed\":", f);
        cli_json_double(f, (double)c.failed / n);
        fputc(',', f);
    }
    fputs("\"unresolved\":", f);
    cli_json_double(f, (double)(c.unresolved + c.pending) / n);
    fputs("},\"entropy\":{\"basin\":", f);
    cli_json_double(f, sb);
    fputs(",\"boundary\":", f);
    cli_json_double(f, sbb);
    fprintf(f, "},\"impacts\":%" PRIu64 ",\"seconds\":", c.impacts);
    cli_json_double(f, m->seconds);
    fputs("}\n", f);
    return ferror(f) ? -1 : 0;
}

int basin_outputs_open(struct basin_outputs *o, char *err, size_t errlen)
{
    memset(&o->img_o, 0, sizeof o->img_o);
    memset(&o->csv_o, 0, sizeof o->csv_o);
    if (o->image && outfile_open(&o->img_o, o->image) != 0) {
        snprintf(err, errlen, "--out '%s': cannot write: %s", o->image, strerror(errno));
        return -1;
    }
    if (o->csv && outfile_open(&o->csv_o, o->csv) != 0) {
        snprintf(err, errlen, "--csv '%s': cannot write: %s", o->csv, strerror(errno));
        outfile_abort(&o->img_o);
        return -1;
    }
    return 0;
}

void basin_outputs_abort(struct basin_outputs *o)
{
    outfile_abort(&o->img_o);
    outfile_abort(&o->csv_o);
}

int basin_outputs_write(struct basin_outputs *o, const struct basin_map *m, int box,
                        char *err, size_t errlen)
{
    const char *failed = 0;
    if (o->image) {
        int fmt = basin_image_format(o->image);
        int rc = fmt == 2 ? basin_write_ppm(o->img_o.f, m) : basin_write_pgm(o->img_o.f, m);
        if (rc != 0)
            failed = o->image;
    }
    if (!failed && o->csv && basin_write_csv(o->csv_o.f, m) != 0)
        failed = o->csv;
    /* commit the files first, the JSON on stdout last (all or nothing as
     * far as the files go) */
    if (!failed && o->image && outfile_commit(&o->img_o) != 0)
        failed = o->image;
    if (!failed && o->csv && outfile_commit(&o->csv_o) != 0) {
        failed = o->csv;
        /* the pair is written whole or not at all: a regular image file
         * just renamed into place goes again */
        struct stat st;
        if (o->image && strcmp(o->image, "-") != 0 && stat(o->image, &st) == 0 &&
            S_ISREG(st.st_mode))
            unlink(o->image);
    }
    if (failed) {
        snprintf(err, errlen, "cannot write '%s': %s", failed, strerror(errno));
        basin_outputs_abort(o);
        return -1;
    }
    if (o->json && (basin_write_json(stdout, m, box) != 0 || fflush(stdout) != 0)) {
        clearerr(stdout);
        snprintf(err, errlen, "cannot write the summary to stdout: %s", strerror(errno));
        return -1;
    }
    return 0;
}
