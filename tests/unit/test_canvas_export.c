/* Unit tests for canvas export: row bytes, txt, ANSI, SVG and the atomic
 * path writer. */
#include "canvas.h"
#include "testlib.h"

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Exports to a memory buffer (caller frees). */
static char *export_str(const struct canvas *c, enum canvas_format fmt)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return NULL;
    int rc = canvas_export(c, f, fmt);
    fclose(f);
    CHECK_INT(rc, 0);
    return buf;
}

/* A 4 x 2 grid: "a&<>" in red on row 0 (cells 1..2 on a blue background),
 * a braille dot and bold "B" on row 1. */
static struct canvas *sample(enum canvas_depth depth)
{
    struct canvas *c = canvas_create(4, 2, CANVAS_BRAILLE);
    canvas_set_depth(c, depth);
    canvas_text(c, 0, 0, "a&<>", -1, 196, -1, 0);
    canvas_set_cell(c, 1, 0, '&', 196, 21, 0);
    canvas_set_cell(c, 2, 0, '<', 196, 21, 0);
    canvas_set_cell(c, 0, 1, 0x2801, 46, -1, 0);
    canvas_set_cell(c, 1, 1, 'B', -1, -1, CANVAS_ATTR_BOLD);
    return c;
}

TEST(canvas_row_utf8_bytes)
{
    struct canvas *c = sample(CANVAS_DEPTH_256);
    char buf[64];
    CHECK_INT(canvas_row_utf8(c, 1, buf, sizeof buf), 3 + 3);
    CHECK(strcmp(buf, "\xe2\xa0\x81" "B  ") == 0);
    /* Too small: cut before a code point, never inside one. */
    char small[3];
    CHECK_INT(canvas_row_utf8(c, 1, small, sizeof small), 6);
    CHECK_INT(small[0], 0);
    char five[5];
    canvas_row_utf8(c, 1, five, sizeof five);
    CHECK(strcmp(five, "\xe2\xa0\x81" "B") == 0);
    CHECK_INT(canvas_row_utf8(c, 2, buf, sizeof buf), 0);
    CHECK_INT(canvas_row_utf8(c, -1, buf, sizeof buf), 0);
    CHECK_INT(canvas_row_utf8(c, 0, NULL, 0), 4);
    canvas_free(c);
}

TEST(canvas_export_txt)
{
    struct canvas *c = sample(CANVAS_DEPTH_256);
    char *s = export_str(c, CANVAS_FMT_TXT);
    CHECK(s && strcmp(s, "a&<>\n\xe2\xa0\x81" "B\n") == 0);
    free(s);
    struct canvas *a = canvas_create(3, 2, CANVAS_ASCII);
    canvas_text(a, 0, 0, "\xe2\x94\x80x\xc3\xa9", -1, 1, -1, 0);
    s = export_str(a, CANVAS_FMT_TXT);
    CHECK(s && strcmp(s, "-x?\n\n") == 0);
    for (const char *p = s; p && *p; p++)
        CHECK((unsigned char)*p < 128);
    free(s);
    struct canvas *z = canvas_create(0, 0, CANVAS_BRAILLE);
    s = export_str(z, CANVAS_FMT_TXT);
    CHECK(s && s[0] == 0);
    free(s);
    canvas_free(z);
    canvas_free(a);
    canvas_free(c);
}

TEST(canvas_export_ansi_depths)
{
    struct canvas *c = sample(CANVAS_DEPTH_256);
    char *s = export_str(c, CANVAS_FMT_ANSI);
    const char *want256 =
        "\033[0;38;5;196ma\033[0;38;5;196;48;5;21m&<\033[0;38;5;196m>\033[0m\n"
        "\033[0;38;5;46m\xe2\xa0\x81\033[0;1mB\033[0m\n";
    CHECK_MSG(s && strcmp(s, want256) == 0, "ansi 256: %s", s ? s : "(null)");
    free(s);
    canvas_set_depth(c, CANVAS_DEPTH_8);
    s = export_str(c, CANVAS_FMT_ANSI);
    const char *want8 = "\033[0;31ma\033[0;31;44m&<\033[0;31m>\033[0m\n"
                        "\033[0;32m\xe2\xa0\x81\033[0;1mB\033[0m\n";
    CHECK_MSG(s && strcmp(s, want8) == 0, "ansi 8: %s", s ? s : "(null)");
    free(s);
    canvas_set_depth(c, CANVAS_DEPTH_NONE);
    s = export_str(c, CANVAS_FMT_ANSI);
    const char *wantnone = "a&<>\n\xe2\xa0\x81\033[0;1mB\033[0m\n";
    CHECK_MSG(s && strcmp(s, wantnone) == 0, "ansi none: %s", s ? s : "(null)");
    free(s);
    canvas_free(c);
}

/* XML-ish well-formedness: tags balance, attributes quoted, and no raw
 * '<' or '&' outside markup (every '&' starts an entity). */
static int xml_ok(const char *s, char *why, size_t cap)
{
    char stack[32][16];
    int depth = 0;
    for (const char *p = s; *p; p++) {
        if (*p == '&') {
            if (strncmp(p, "&amp;", 5) && strncmp(p, "&lt;", 4) &&
                strncmp(p, "&gt;", 4) && strncmp(p, "&quot;", 6) &&
                strncmp(p, "&apos;", 6)) {
                snprintf(why, cap, "bare & at %d", (int)(p - s));
                return 0;
            }
            continue;
        }
        if (*p == '>') {
            snprintf(why, cap, "bare > at %d", (int)(p - s));
            return 0;
        }
        if (*p != '<')
            continue;
        int closing = p[1] == '/';
        const char *n = p + 1 + closing;
        size_t len = strspn(n, "abcdefghijklmnopqrstuvwxyz");
        if (len == 0 || len >= 16) {
            snprintf(why, cap, "bad tag at %d", (int)(p - s));
            return 0;
        }
        /* Scan to the end of the tag, skipping quoted values. */
        const char *q = n + len;
        int selfclose = 0;
        while (*q && *q != '>') {
            if (*q == '"') {
                const char *e = strchr(q + 1, '"');
                if (!e)
                    return 0;
                if (memchr(q + 1, '<', (size_t)(e - q - 1))) {
                    snprintf(why, cap, "< in attribute at %d", (int)(q - s));
                    return 0;
                }
                q = e;
            }
            q++;
        }
        if (!*q)
            return 0;
        selfclose = q[-1] == '/';
        if (closing) {
            if (depth == 0 || strncmp(stack[depth - 1], n, len) ||
                stack[depth - 1][len]) {
                snprintf(why, cap, "unbalanced close at %d", (int)(p - s));
                return 0;
            }
            depth--;
        } else if (!selfclose) {
            if (depth == 32)
                return 0;
            memcpy(stack[depth], n, len);
            stack[depth][len] = 0;
            depth++;
        }
        p = q;
    }
    if (depth) {
        snprintf(why, cap, "%d unclosed", depth);
        return 0;
    }
    return 1;
}

TEST(canvas_export_svg)
{
    struct canvas *c = sample(CANVAS_DEPTH_256);
    char *s = export_str(c, CANVAS_FMT_SVG);
    CHECK(s != NULL);
    if (!s) {
        canvas_free(c);
        return;
    }
    CHECK(strncmp(s, "<svg", 4) == 0);
    size_t n = strlen(s);
    CHECK(n > 7 && strcmp(s + n - 7, "</svg>\n") == 0);
    char why[128] = "";
    CHECK_MSG(xml_ok(s, why, sizeof why), "svg not well-formed: %s", why);
    CHECK(strstr(s, "&amp;&lt;") != NULL);
    CHECK(strstr(s, "&gt;") != NULL);
    /* 4 x 2 cells of 8.4 x 17 px. */
    CHECK(strstr(s, "width=\"33.6\" height=\"34.0\"") != NULL);
    /* One rect for the blue background run of two cells at column 1. */
    CHECK(strstr(s, "<rect x=\"8.4\" y=\"0.0\" width=\"16.8\" height=\"17.0\" "
                    "fill=\"#0000ff\"/>") != NULL);
    CHECK(strstr(s, "fill=\"#ff0000\"") != NULL);
    CHECK(strstr(s, "fill=\"#00ff00\">\xe2\xa0\x81</text>") != NULL);
    CHECK(strstr(s, "font-weight=\"bold\">B</text>") != NULL);
    CHECK(strstr(s, "monospace") != NULL);
    free(s);
    /* No colour: no palette colour anywhere. */
    canvas_set_depth(c, CANVAS_DEPTH_NONE);
    s = export_str(c, CANVAS_FMT_SVG);
    CHECK(s && !strstr(s, "#ff0000") && !strstr(s, "#0000ff"));
    free(s);
    canvas_set_depth(c, CANVAS_DEPTH_8);
    s = export_str(c, CANVAS_FMT_SVG);
    CHECK(s && strstr(s, "fill=\"#cd0000\"")); /* basic red */
    free(s);
    canvas_free(c);
}

TEST(canvas_export_bad_format)
{
    struct canvas *c = sample(CANVAS_DEPTH_256);
    errno = 0;
    CHECK_INT(canvas_export(c, stdout, (enum canvas_format)9), -1);
    CHECK_INT(errno, EINVAL);
    canvas_free(c);
}

TEST(canvas_format_from_path_ext)
{
    CHECK_INT(canvas_format_from_path("a/b.txt"), CANVAS_FMT_TXT);
    CHECK_INT(canvas_format_from_path("x.ANS"), CANVAS_FMT_ANSI);
    CHECK_INT(canvas_format_from_path("x.ansi"), CANVAS_FMT_ANSI);
    CHECK_INT(canvas_format_from_path("x.svg"), CANVAS_FMT_SVG);
    CHECK_INT(canvas_format_from_path("x.png"), -1);
    CHECK_INT(canvas_format_from_path("svg"), -1);
    CHECK_INT(canvas_format_from_path(NULL), -1);
}
