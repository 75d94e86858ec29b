/* render.c: the whole screen onto a canvas, and key/mouse dispatch
 * (include/tui.h).  No curses here: the live loop (app.c) blits the canvas,
 * the snapshot command exports it.
 *
 * Screen: panes (a header row with the view's key and title, a note and a
 * label legend on the right; the view below), thin rules between panes,
 * status rows, then one row for the prompt, a message or the key hint;
 * the help overlay on top; a plain message when the terminal is too small.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "outfile.h"
#include "tui.h"
#include "tui_presets.h"
#include "tui_view.h"
#include "xalloc.h"

struct ui {
    struct ui_state st;
    struct ui_theme theme;
    struct ui_options opt;
    enum canvas_mode mode;
    enum canvas_depth depth;
    const struct engine_view *ev;
    struct view_ctx ctx[UI_MAX_VIEWS];
    int nviews;
    int dash[UI_MAX_PANES];
    int ndash;
    struct ui_layout layout;
};

struct ui *ui_create(const struct engine_config *cfg, const struct ui_options *opt,
                     enum canvas_mode mode, enum canvas_depth depth,
                     const struct engine_view *ev)
{
    struct ui *u = xcalloc(1, sizeof *u);
    u->opt = *opt;
    u->mode = mode;
    u->depth = depth;
    u->ev = ev;
    ui_state_init(&u->st, cfg, mode == CANVAS_ASCII);
    ui_theme_init(&u->theme, opt->light);
    u->nviews = ui_view_count < UI_MAX_VIEWS ? ui_view_count : UI_MAX_VIEWS;
    for (int i = 0; i < u->nviews; i++) {
        struct view_ctx *x = &u->ctx[i];
        x->ev = ev;
        x->st = &u->st;
        x->theme = &u->theme;
        x->mode = mode;
        x->depth = depth;
        x->threads = opt->threads;
        x->state = ui_view_table[i]->create ? ui_view_table[i]->create() : NULL;
    }
    /* dashboard: views with a dashboard order, by that order */
    for (int order = 1; order <= 64 && u->ndash < UI_MAX_PANES; order++)
        for (int i = 0; i < u->nviews && u->ndash < UI_MAX_PANES; i++)
            if (ui_view_table[i]->dashboard == order)
                u->dash[u->ndash++] = i;
    return u;
}

void ui_free(struct ui *u)
{
    if (!u)
        return;
    for (int i = 0; i < u->nviews; i++)
        if (ui_view_table[i]->destroy)
            ui_view_table[i]->destroy(u->ctx[i].state);
    free(u);
}

struct ui_state *ui_get_state(struct ui *u) { return &u->st; }
const struct ui_layout *ui_get_layout(const struct ui *u) { return &u->layout; }

int ui_select(struct ui *u, const char *name)
{
    if (!name || !strcmp(name, "dashboard")) {
        u->st.maximised = 0;
        u->st.focus = u->ndash > 0 ? u->dash[0] : 0;
        return 0;
    }
    int i = ui_view_find(name);
    if (i < 0)
        return -1;
    u->st.focus = i;
    u->st.maximised = 1;
    return 0;
}

/* ---------------------------------------------------------------- pieces */

static void fill_row(struct canvas *c, int x, int y, int w)
{
    struct canvas_rect r = {x, y, w, 1};
    canvas_clear_rect(c, &r);
}

static void too_small(struct ui *u, struct canvas *c, int w, int h)
{
    char a[64], b[64];
    snprintf(a, sizeof a, "terminal too small (%dx%d)", w, h);
    snprintf(b, sizeof b, "need at least %dx%d", UI_MIN_W, UI_MIN_H);
    int y = h / 2 - 1;
    if (y < 0)
        y = 0;
    int la = canvas_utf8_len(a), lb = canvas_utf8_len(b);
    canvas_text(c, la < w ? (w - la) / 2 : 0, y, a, w, u->theme.fg, CANVAS_COLOR_DEFAULT,
                CANVAS_ATTR_BOLD);
    canvas_text(c, lb < w ? (w - lb) / 2 : 0, y + 1, b, w, u->theme.fg, CANVAS_COLOR_DEFAULT, 0);
}

/* Header row: "1 title" left, note and legend right. */
static void header(struct ui *u, struct canvas *c, const struct ui_pane *pn, int focused)
{
    const struct ui_view_def *v = ui_view_table[pn->view];
    struct view_ctx *x = &u->ctx[pn->view];
    int y = pn->r.y, x0 = pn->r.x, w = pn->r.w;
    char left[128];
    snprintf(left, sizeof left, "%s%c %s", focused ? (u->mode == CANVAS_BRAILLE ? "▶" : ">") : " ",
             v->key, u->mode == CANVAS_BRAILLE ? v->title : v->title_ascii);
    int used = canvas_text(c, x0, y, left, w, focused ? u->theme.focus : u->theme.title,
                           CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
    /* right side: legend entries, then the note to their left */
    const struct engine_view *ev = u->ev;
    int right = x0 + w;
    if (x->legend && w - used > 30) {
        int nl = ev->attr_ready ? ev->attrs.n + 1 : 1;
        for (int k = nl - 1; k >= 0; k--) {
            const char *name;
            int col;
            if (!ev->attr_ready) {
                name = "labels ?";
                col = u->theme.unknown;
            } else if (k == ev->attrs.n) {
                name = "none";
                col = u->theme.none;
            } else {
                name = ev->attrs.a[k].label;
                col = ui_label_color(&u->theme, k, ev->attrs.chaotic_index);
            }
            char t[40];
            snprintf(t, sizeof t, "%s %s", u->mode == CANVAS_BRAILLE ? "●" : "o", name);
            int len = canvas_utf8_len(t) + 1;
            if (right - len < x0 + used + 2)
                break;
            right -= len;
            canvas_text(c, right, y, t, len, col, CANVAS_COLOR_DEFAULT, 0);
        }
    }
    if (x->note[0]) {
        int len = canvas_utf8_len(x->note);
        if (right - len - 1 >= x0 + used + 1) {
            right -= len + 1;
            canvas_text(c, right, y, x->note, len, u->theme.dim, CANVAS_COLOR_DEFAULT, 0);
        }
    }
}

static void rules(struct ui *u, struct canvas *c)
{
    uint32_t g = u->mode == CANVAS_BRAILLE ? 0x2502 : '|';
    for (int i = 0; i < u->layout.npanes; i++) {
        const struct canvas_rect *r = &u->layout.panes[i].r;
        if (r->x <= 0)
            continue;
        for (int y = r->y; y < r->y + r->h; y++)
            canvas_set_cell(c, r->x - 1, y, g, u->theme.dim, CANVAS_COLOR_DEFAULT, 0);
    }
}

static void status_area(struct ui *u, struct canvas *c,
                        char rows[UI_MAX_STATUS_ROWS][UI_STATUS_ROW_MAX], int nrows)
{
    const struct canvas_rect *s = &u->layout.status;
    for (int i = 0; i < nrows && i < s->h - 1; i++) {
        fill_row(c, 0, s->y + i, s->w);
        canvas_text(c, 0, s->y + i, rows[i], s->w, u->theme.fg, CANVAS_COLOR_DEFAULT,
                    i == 0 ? CANVAS_ATTR_BOLD : 0);
    }
    int y = s->y + s->h - 1;
    fill_row(c, 0, y, s->w);
    struct ui_state *st = &u->st;
    if (st->prompt_active) {
        char line[UI_PROMPT_MAX + 4];
        snprintf(line, sizeof line, ":%s_", st->prompt);
        int len = canvas_utf8_len(line);
        int skip = len > s->w ? len - s->w : 0; /* keep the cursor in view */
        canvas_text(c, 0, y, line + skip, s->w, u->theme.fg, CANVAS_COLOR_DEFAULT,
                    CANVAS_ATTR_BOLD);
    } else if (st->message[0]) {
        canvas_text(c, 0, y, st->message, s->w, st->message_error ? u->theme.error : u->theme.message,
                    CANVAS_COLOR_DEFAULT, st->message_error ? CANVAS_ATTR_BOLD : 0);
    } else {
        const char *hint = s->w >= 100
                               ? "? help  q quit  space pause  [ ] alpha  - + sigma  : prompt  "
                                 "Tab view  z zoom  p snapshot  < > speed"
                               : "? help  q quit  space pause  [ ] alpha  - + sigma  : prompt";
        canvas_text(c, 0, y, hint, s->w, u->theme.dim, CANVAS_COLOR_DEFAULT, 0);
    }
}

static void help_overlay(struct ui *u, struct canvas *c, int w, int h)
{
    int n = ui_help_count();
    int maxlen = 0;
    for (int i = 0; i < n; i++) {
        int l = canvas_utf8_len(ui_help_line(i));
        if (l > maxlen)
            maxlen = l;
    }
    int bw = maxlen + 4, cols = 1;
    if (n + 2 > h - 2 && 2 * bw + 1 <= w - 2) { /* two columns if that fits and helps */
        cols = 2;
    }
    int per = (n + cols - 1) / cols;
    int boxw = cols * (maxlen + 2) + 2 + (cols - 1) * 2;
    if (boxw > w - 2)
        boxw = w - 2;
    int boxh = per + 3;
    if (boxh > h - 1)
        boxh = h - 1;
    int bx = (w - boxw) / 2, by = (h - boxh) / 2;
    struct canvas_rect r = {bx, by, boxw, boxh};
    canvas_clear_rect(c, &r);
    int fg = u->theme.fg, dim = u->theme.dim;
    int bra = u->mode == CANVAS_BRAILLE;
    for (int x = bx; x < bx + boxw; x++) {
        canvas_set_cell(c, x, by, bra ? 0x2500 : '-', dim, CANVAS_COLOR_DEFAULT, 0);
        canvas_set_cell(c, x, by + boxh - 1, bra ? 0x2500 : '-', dim, CANVAS_COLOR_DEFAULT, 0);
    }
    for (int y = by; y < by + boxh; y++) {
        canvas_set_cell(c, bx, y, bra ? 0x2502 : '|', dim, CANVAS_COLOR_DEFAULT, 0);
        canvas_set_cell(c, bx + boxw - 1, y, bra ? 0x2502 : '|', dim, CANVAS_COLOR_DEFAULT, 0);
    }
    canvas_set_cell(c, bx, by, bra ? 0x250C : '+', dim, CANVAS_COLOR_DEFAULT, 0);
    canvas_set_cell(c, bx + boxw - 1, by, bra ? 0x2510 : '+', dim, CANVAS_COLOR_DEFAULT, 0);
    canvas_set_cell(c, bx, by + boxh - 1, bra ? 0x2514 : '+', dim, CANVAS_COLOR_DEFAULT, 0);
    canvas_set_cell(c, bx + boxw - 1, by + boxh - 1, bra ? 0x2518 : '+', dim,
                    CANVAS_COLOR_DEFAULT, 0);
    canvas_text(c, bx + 2, by, " rattle keys (any key closes) ", boxw - 4, u->theme.focus,
                CANVAS_COLOR_DEFAULT, CANVAS_ATTR_BOLD);
    int rows = boxh - 3;
    int colw = (boxw - 2) / cols;
    for (int i = 0; i < n; i++) {
        int col = i / per, row = i % per;
        if (row >= rows) {
            if (row == rows)
                canvas_text(c, bx + 2 + col * colw, by + 1 + rows, "... (all: rattle --help)",
                            colw - 1, dim, CANVAS_COLOR_DEFAULT, 0);
            continue;
        }
        const char *line = ui_help_line(i);
        int heading = line[0] != ' ';
        canvas_text(c, bx + 2 + col * colw, by + 1 + row, line, colw - 1, heading ? u->theme.focus : fg,
                    CANVAS_COLOR_DEFAULT, heading ? CANVAS_ATTR_BOLD : 0);
    }
}

/* Light theme: the whole screen black on white, whatever the terminal's
 * own colours (cells with default colours get the theme's). */
static void paint_theme(struct ui *u, struct canvas *c)
{
    if (!u->theme.light || u->depth == CANVAS_DEPTH_NONE)
        return;
    int w = canvas_width(c), h = canvas_height(c);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            const struct canvas_cell *k = canvas_cell(c, x, y);
            if (k->fg >= 0 && k->bg >= 0)
                continue;
            canvas_set_cell(c, x, y, k->glyph, k->fg >= 0 ? k->fg : u->theme.fg,
                            k->bg >= 0 ? k->bg : u->theme.bg, k->attr);
        }
}

void ui_render(struct ui *u, struct canvas *c, int w, int h)
{
    canvas_resize(c, w, h);
    canvas_set_depth(c, u->depth);
    canvas_clear(c);
    if (w < UI_MIN_W || h < UI_MIN_H) {
        memset(&u->layout, 0, sizeof u->layout);
        u->layout.w = w;
        u->layout.h = h;
        u->layout.too_small = 1;
        too_small(u, c, w, h);
        paint_theme(u, c);
        return;
    }
    char rows[UI_MAX_STATUS_ROWS][UI_STATUS_ROW_MAX];
    int nrows = ui_status_format(u->ev, &u->st, w, rows);
    if (u->st.focus < 0 || u->st.focus >= u->nviews)
        u->st.focus = 0;
    ui_layout_compute(w, h, nrows, u->dash, u->ndash, u->st.focus, u->st.maximised, &u->layout);
    for (int i = 0; i < u->layout.npanes; i++) {
        const struct ui_pane *pn = &u->layout.panes[i];
        struct view_ctx *x = &u->ctx[pn->view];
        x->note[0] = '\0';
        x->legend = 0;
        x->focused = pn->view == u->st.focus;
        struct canvas_rect body = {pn->r.x, pn->r.y + 1, pn->r.w, pn->r.h - 1};
        if (ui_view_table[pn->view]->update)
            ui_view_table[pn->view]->update(x, body);
        ui_view_table[pn->view]->draw(x, c, body);
        fill_row(c, pn->r.x, pn->r.y, pn->r.w);
        header(u, c, pn, x->focused && (u->layout.npanes > 1 || 1));
    }
    rules(u, c);
    status_area(u, c, rows, nrows);
    if (u->st.help)
        help_overlay(u, c, w, h);
    paint_theme(u, c);
}

/* --------------------------------------------------------------- input */

static int pane_visible(const struct ui *u, int view)
{
    for (int i = 0; i < u->layout.npanes; i++)
        if (u->layout.panes[i].view == view)
            return 1;
    return 0;
}

enum ui_result ui_key(struct ui *u, int key)
{
    struct ui_state *st = &u->st;
    enum ui_result pr = ui_presets_key(st, u->ev, key); /* presets, tour, ramp (issue 5) */
    if (pr != UI_PASS)
        return pr;
    if (!st->prompt_active && !st->help) {
        for (int i = 0; i < u->nviews; i++)
            if (key == ui_view_table[i]->key) {
                if (st->focus == i && pane_visible(u, i) && u->layout.npanes > 1)
                    return UI_HANDLED;
                st->focus = i;
                return UI_RELAYOUT;
            }
        const struct ui_view_def *v = ui_view_table[st->focus];
        if (v->handle_key) {
            enum ui_result r = v->handle_key(&u->ctx[st->focus], key);
            if (r != UI_PASS)
                return r;
        }
    }
    return ui_state_key(st, key, u->nviews);
}

enum ui_result ui_mouse(struct ui *u, int press_x, int press_y, int x, int y)
{
    int k = ui_layout_pane_at(&u->layout, press_x, press_y);
    if (k < 0 || u->st.help || u->st.prompt_active)
        return UI_PASS;
    int view = u->layout.panes[k].view;
    enum ui_result r = UI_PASS;
    if (u->st.focus != view) {
        u->st.focus = view;
        r = UI_REDRAW;
    }
    const struct ui_view_def *v = ui_view_table[view];
    if (v->handle_mouse) {
        struct ui_mouse m = {press_x, press_y, x, y};
        enum ui_result vr = v->handle_mouse(&u->ctx[view], &m);
        if (vr > r)
            r = vr;
    }
    return r;
}

int ui_busy(const struct ui *u)
{
    for (int i = 0; i < u->nviews; i++)
        if (ui_view_table[i]->busy && ui_view_table[i]->busy(u->ctx[i].state))
            return 1;
    return 0;
}

void ui_finish_jobs(struct ui *u)
{
    for (int i = 0; i < u->nviews; i++)
        if (ui_view_table[i]->finish)
            ui_view_table[i]->finish(&u->ctx[i]);
}

int ui_snapshot_files(const struct canvas *c, const char *dir, char *name, size_t cap)
{
    static const char *const ext[3] = {"txt", "ans", "svg"};
    static const enum canvas_format fmt[3] = {CANVAS_FMT_TXT, CANVAS_FMT_ANSI, CANVAS_FMT_SVG};
    if (!dir || !*dir)
        dir = ".";
    char base[4096];
    for (int k = 1; k < 100000; k++) {
        char probe[4200];
        snprintf(base, sizeof base, "%s/rattle-snap-%d", dir, k);
        snprintf(probe, sizeof probe, "%s.txt", base);
        if (access(probe, F_OK) != 0)
            break;
    }
    for (int i = 0; i < 3; i++) {
        char path[4200];
        snprintf(path, sizeof path, "%s.%s", base, ext[i]);
        struct outfile o;
        if (outfile_open(&o, path) != 0)
            return -1;
        if (canvas_export(c, o.f, fmt[i]) != 0) {
            outfile_abort(&o);
            return -1;
        }
        if (outfile_commit(&o) != 0)
            return -1;
    }
    const char *shown = base;
    if (!strncmp(base, "./", 2))
        shown = base + 2;
    snprintf(name, cap, "%s.{txt,ans,svg}", shown);
    return 0;
}
