/* basin_io.c: basin maps to files (Netpbm images, CSV, tile files) and the
 * write-whole-or-not-at-all output files; formats in include/basin.h. */
#include "basin.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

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

static int parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end || !isfinite(x))
        return -1;
    *out = x;
    return 0;
}

static int tile_fail(char *err, size_t n, const char *what, int line)
{
    snprintf(err, n, "%s (line %d)", what, line);
    return -1;
}

int basin_tile_read(FILE *f, struct basin_map *m, int *k, int *n, char *err, size_t errlen)
{
    char buf[512], key[32], a[160], b[160];
    int line = 0;
    memset(m, 0, sizeof *m);
    struct basin_spec *s = &m->spec;
    struct basin_meta *t = &m->meta;
#define NEXT(want)                                                                         \
    do {                                                                                   \
        line++;                                                                            \
        if (read_line(f, buf, sizeof buf) != 0)                                            \
            return tile_fail(err, errlen, "truncated or overlong header", line);           \
        a[0] = b[0] = 0;                                                                   \
        if (sscanf(buf, "%31s %159s %159s", key, a, b) < 2 || strcmp(key, want) != 0)      \
            return tile_fail(err, errlen, "expected '" want " ...'", line);                \
    } while (0)
#define DBL(str, dst)                                                                      \
    do {                                                                                   \
        if (parse_double(str, dst) != 0)                                                   \
            return tile_fail(err, errlen, "bad number", line);                             \
    } while (0)
    line++;
    if (read_line(f, buf, sizeof buf) != 0 || strcmp(buf, TILE_MAGIC) != 0)
        return tile_fail(err, errlen, "not a rattle basin tile (first line is not '" TILE_MAGIC "')", line);
    NEXT("alpha"); DBL(a, &t->p.alpha);
    NEXT("beta"); DBL(a, &t->p.beta);
    NEXT("gamma"); DBL(a, &t->p.gamma);
    NEXT("r"); DBL(a, &t->p.r);
    double x;
    NEXT("width"); DBL(a, &x); s->width = (int)x;
    if (x != s->width) return tile_fail(err, errlen, "bad width", line);
    NEXT("height"); DBL(a, &x); s->height = (int)x;
    if (x != s->height) return tile_fail(err, errlen, "bad height", line);
    NEXT("v0"); DBL(a, &s->v0_lo); DBL(b, &s->v0_hi);
    NEXT("tau0"); DBL(a, &s->tau0_lo); DBL(b, &s->tau0_hi);
    NEXT("s0"); DBL(a, &s->s0);
    NEXT("max_impacts"); DBL(a, &x); s->max_impacts = (int)x;
    if (x != s->max_impacts) return tile_fail(err, errlen, "bad max_impacts", line);
    NEXT("attr_samples"); DBL(a, &x); t->attr_samples = (int)x;
    NEXT("attr_seed");
    {
        char *end;
        errno = 0;
        t->attr_seed = strtoull(a, &end, 10);
        if (*end || errno)
            return tile_fail(err, errlen, "bad attr_seed", line);
    }
    const char *why;
    if (basin_spec_check(s, &why) != 0)
        return tile_fail(err, errlen, why, line);
    NEXT("attractors"); DBL(a, &x);
    if (x < 0 || x > ATTR_MAX || x != (int)x)
        return tile_fail(err, errlen, "bad attractor count", line);
    t->nattr = (int)x;
    for (int q = 0; q < t->nattr; q++) {
        NEXT("attractor");
        /* a label longer than the field is cut (labels are "A", "chaotic"...) */
        snprintf(t->attr_label[q], sizeof t->attr_label[0], "%.*s",
                 (int)sizeof t->attr_label[0] - 1, a);
        const char *id = strstr(buf + strlen("attractor "), " ");
        snprintf(t->attr_id[q], sizeof t->attr_id[0], "%s", id ? id + 1 : "");
    }
    NEXT("tile"); DBL(a, &x); *k = (int)x;
    DBL(b, &x); *n = (int)x;
    int row0, rows;
    if (basin_tile_rows(s->height, *k, *n, &row0, &rows) != 0)
        return tile_fail(err, errlen, "bad tile K N", line);
    NEXT("rows"); DBL(a, &x); m->row0 = (int)x;
    DBL(b, &x); m->rows = (int)x;
    if (m->row0 != row0 || m->rows != rows)
        return tile_fail(err, errlen, "rows do not match tile K of N", line);
    NEXT("seconds"); DBL(a, &m->seconds);
    line++;
    if (read_line(f, buf, sizeof buf) != 0 || strcmp(buf, "cells") != 0)
        return tile_fail(err, errlen, "expected 'cells'", line);
#undef NEXT
#undef DBL
    struct basin_spec spec = *s;
    struct basin_meta meta = *t;
    double secs = m->seconds;
    basin_map_alloc(m, &spec, row0, rows);
    m->meta = meta;
    m->seconds = secs;
    int W = spec.width;
    for (int jr = 0; jr < rows; jr++) {
        line++;
        for (int i = 0; i < W; i++) {
            int code;
            long imp;
            int sep = i + 1 < W ? ' ' : '\n';
            if (fscanf(f, "%d:%ld", &code, &imp) != 2 || fgetc(f) != sep) {
                basin_map_free(m);
                return tile_fail(err, errlen, "bad or missing cell", line);
            }
            if (code < ATTR_FAILED || code >= t->nattr || imp < 0 || imp > INT32_MAX) {
                basin_map_free(m);
                return tile_fail(err, errlen, "cell value out of range", line);
            }
            size_t c = (size_t)jr * (size_t)W + (size_t)i;
            m->code[c] = (int8_t)code;
            m->impacts[c] = (int32_t)imp;
        }
    }
    line++;
    if (read_line(f, buf, sizeof buf) != 0 || strcmp(buf, "end") != 0 || fgetc(f) != EOF) {
        basin_map_free(m);
        return tile_fail(err, errlen, "expected 'end' and the end of the file", line);
    }
    return 0;
}

/* ---- whole-or-nothing output files ------------------------------------------ */

int basin_out_open(struct basin_out *o, const char *path)
{
    memset(o, 0, sizeof *o);
    if (strcmp(path, "-") == 0) {
        o->path = xstrdup(path);
        o->f = stdout;
        return 0;
    }
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    const char *base = slash ? slash + 1 : path;
    struct stat st;
    if (!*base || (stat(path, &st) == 0 && S_ISDIR(st.st_mode))) {
        errno = EISDIR;
        return -1;
    }
    size_t n = dirlen + strlen(base) + 16;
    char *tmp = xmalloc(n);
    snprintf(tmp, n, "%.*s.%s.tmp.XXXXXX", (int)dirlen, path, base);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int e = errno;
        free(tmp);
        errno = e;
        return -1;
    }
    /* mkstemp makes the file 0600: give it the usual 0666 & ~umask */
    mode_t um = umask(0);
    umask(um);
    if (fchmod(fd, 0666 & ~um) != 0) {
        /* not fatal: the file stays private */
    }
    FILE *f = fdopen(fd, "w");
    if (!f) {
        int e = errno;
        close(fd);
        unlink(tmp);
        free(tmp);
        errno = e;
        return -1;
    }
    o->path = xstrdup(path);
    o->tmp = tmp;
    o->f = f;
    return 0;
}

int basin_out_commit(struct basin_out *o)
{
    int rc = 0;
    if (!o->f)
        return -1;
    if (!o->tmp) { /* stdout */
        rc = fflush(o->f) == 0 && !ferror(o->f) ? 0 : -1;
        o->f = 0;
        free(o->path);
        o->path = 0;
        return rc;
    }
    int bad = fflush(o->f) != 0 || ferror(o->f);
    if (!bad && fsync(fileno(o->f)) != 0 && errno != EINVAL)
        bad = 1;
    int e = errno;
    if (fclose(o->f) != 0)
        bad = 1, e = errno;
    o->f = 0;
    if (!bad && rename(o->tmp, o->path) != 0)
        bad = 1, e = errno;
    if (bad)
        unlink(o->tmp);
    free(o->tmp);
    free(o->path);
    o->tmp = o->path = 0;
    errno = e;
    return bad ? -1 : 0;
}

void basin_out_abort(struct basin_out *o)
{
    if (o->f && o->tmp) {
        fclose(o->f);
        unlink(o->tmp);
    }
    free(o->tmp);
    free(o->path);
    memset(o, 0, sizeof *o);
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

static void json_double(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.17g", x);
    else
        fputs("null", f);
}

/* Labels are "A".."P" (attr.h), no escaping needed; quoted as they are. */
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
    fputs("{\"params\":{\"alpha\":", f);
    json_double(f, t->p.alpha);
    fputs(",\"beta\":", f);
    json_double(f, t->p.beta);
    fputs(",\"gamma\":", f);
    json_double(f, t->p.gamma);
    fputs(",\"r\":", f);
    json_double(f, t->p.r);
    fprintf(f, ",\"max_impacts\":%d,\"attr_samples\":%d,\"attr_seed\":%" PRIu64 "}", s->max_impacts,
            t->attr_samples, t->attr_seed);
    fprintf(f, ",\"grid\":{\"width\":%d,\"height\":%d,\"v0\":[", s->width, s->height);
    json_double(f, s->v0_lo);
    fputc(',', f);
    json_double(f, s->v0_hi);
    fputs("],\"tau0\":[", f);
    json_double(f, s->tau0_lo);
    fputc(',', f);
    json_double(f, s->tau0_hi);
    fputs("],\"s0\":", f);
    json_double(f, s->s0);
    fputs("},\"fractions\":{", f);
    for (int k = 0; k < t->nattr; k++) {
        fprintf(f, "\"%s\":", t->attr_label[k]);
        json_double(f, (double)c.attr[k] / n);
        fputc(',', f);
    }
    if (c.other) {
        fputs("\"other\":", f);
        json_double(f, (double)c.other / n);
        fputc(',', f);
    }
    if (c.chaotic) {
        fputs("\"chaotic\":", f);
        json_double(f, (double)c.chaotic / n);
        fputc(',', f);
    }
    if (c.failed) {
        fputs("\"failed\":", f);
        json_double(f, (double)c.failed / n);
        fputc(',', f);
    }
    fputs("\"unresolved\":", f);
    json_double(f, (double)(c.unresolved + c.pending) / n);
    fputs("},\"entropy\":{\"basin\":", f);
    json_double(f, sb);
    fputs(",\"boundary\":", f);
    json_double(f, sbb);
    fprintf(f, "},\"impacts\":%" PRIu64 ",\"seconds\":", c.impacts);
    json_double(f, m->seconds);
    fputs("}\n", f);
    return ferror(f) ? -1 : 0;
}

int basin_outputs_open(struct basin_outputs *o, char *err, size_t errlen)
{
    memset(&o->img_o, 0, sizeof o->img_o);
    memset(&o->csv_o, 0, sizeof o->csv_o);
    if (o->image && basin_out_open(&o->img_o, o->image) != 0) {
        snprintf(err, errlen, "cannot write '%s': %s", o->image, strerror(errno));
        return -1;
    }
    if (o->csv && basin_out_open(&o->csv_o, o->csv) != 0) {
        snprintf(err, errlen, "cannot write '%s': %s", o->csv, strerror(errno));
        basin_out_abort(&o->img_o);
        return -1;
    }
    return 0;
}

void basin_outputs_abort(struct basin_outputs *o)
{
    basin_out_abort(&o->img_o);
    basin_out_abort(&o->csv_o);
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
    if (!failed && o->image && basin_out_commit(&o->img_o) != 0)
        failed = o->image;
    if (!failed && o->csv && basin_out_commit(&o->csv_o) != 0) {
        failed = o->csv;
        if (o->image && strcmp(o->image, "-") != 0)
            unlink(o->image); /* the pair is written whole or not at all */
    }
    if (failed) {
        snprintf(err, errlen, "cannot write '%s': %s", failed, strerror(errno));
        basin_outputs_abort(o);
        return -1;
    }
    if (o->json && (basin_write_json(stdout, m, box) != 0 || fflush(stdout) != 0)) {
        snprintf(err, errlen, "cannot write the summary to stdout: %s", strerror(errno));
        return -1;
    }
    return 0;
}
