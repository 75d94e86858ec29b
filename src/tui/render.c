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
    int help_top;   /* first help row shown */
    int help_page;  /* help rows visible (from the last render) */
    int msg_rows;   /* rows of the message (1, or 2 for a long caption) */
    unsigned char shown[UI_MAX_VIEWS]; /* drawn in the last laid-out frame */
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
    /* right side: the key (legend), then the note to its left */
    const struct engine_view *ev = u->ev;
    int right = x0 + w;
    int colour = u->depth != CANVAS_DEPTH_NONE;
    int bra = u->mode == CANVAS_BRAILLE;
    int lg = x->legend;
    if ((lg & UI_LEGEND_DENSITY) && w - used > 34) {
        int n = 7 + 8 + 6;
        int got = canvas_density_key(c, right - n, y, n, u->theme.ramp, u->theme.n_ramp, 8,
                                     u->theme.dim);
        if (got)
            right -= n + 1;
    }
    struct key_entry {
        char text[40];
        int col;
    } ent[ATTR_MAX + 4];
    int ne = 0;
    if (lg & UI_LEGEND_LETTERS) {
        snprintf(ent[ne].text, sizeof ent[ne].text, "letters: attractor, ~ transient");
        ent[ne++].col = u->theme.dim;
    }
    if ((lg & (UI_LEGEND_LABELS | UI_LEGEND_BIF)) && colour) {
        const char *dot = bra ? "●" : "o";
        if (!ev->attr_ready) {
            snprintf(ent[ne].text, sizeof ent[ne].text, "%s labels ?", dot);
            ent[ne++].col = u->theme.unknown;
        } else {
            for (int k = 0; k < ev->attrs.n && ne < ATTR_MAX; k++) {
                snprintf(ent[ne].text, sizeof ent[ne].text, "%s %s", dot, ev->attrs.a[k].label);
                ent[ne++].col = ui_label_color(&u->theme, k, ev->attrs.chaotic_index);
            }
            if (lg & UI_LEGEND_BIF) {
                snprintf(ent[ne].text, sizeof ent[ne].text, "%s other periods", dot);
                ent[ne++].col = u->theme.label[2];
                snprintf(ent[ne].text, sizeof ent[ne].text, "%s chaotic", dot);
                ent[ne++].col = u->theme.none;
            } else {
                snprintf(ent[ne].text, sizeof ent[ne].text, "%s none", dot);
                ent[ne++].col = u->theme.none;
            }
        }
    }
    if (w - used > 30)
        for (int k = ne - 1; k >= 0; k--) {
            int len = canvas_utf8_len(ent[k].text) + 1;
            if (right - len < x0 + used + 2)
                break;
            right -= len;
            canvas_text(c, right, y, ent[k].text, len, ent[k].col, CANVAS_COLOR_DEFAULT, 0);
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

/* Advances over n code points of UTF-8 s (or to its end). */
static const char *skip_cells(const char *s, int n)
{
    while (*s && n > 0) {
        s++;
        while ((*s & 0xC0) == 0x80)
            s++;
        n--;
    }
    return s;
}

static void status_area(struct ui *u, struct canvas *c,
                        char rows[UI_MAX_STATUS_ROWS][UI_STATUS_ROW_MAX], int nrows)
{
    const struct canvas_rect *s = &u->layout.status;
    int mrows = u->msg_rows > 1 && s->h >= nrows + 2 ? 2 : 1;
    for (int i = 0; i < nrows && i < s->h - mrows; i++) {
        fill_row(c, 0, s->y + i, s->w);
        canvas_text(c, 0, s->y + i, rows[i], s->w, u->theme.fg, CANVAS_COLOR_DEFAULT,
                    i == 0 ? CANVAS_ATTR_BOLD : 0);
    }
    int y = s->y + s->h - mrows;
    for (int i = 0; i < mrows; i++)
        fill_row(c, 0, y + i, s->w);
    struct ui_state *st = &u->st;
    if (st->prompt_active) {
        char line[UI_PROMPT_MAX + 4];
        snprintf(line, sizeof line, ":%s_", st->prompt);
        int len = canvas_utf8_len(line);
        int skip = len > s->w ? len - s->w : 0; /* keep the cursor in view */
        canvas_text(c, 0, y, line + skip, s->w, u->theme.fg, CANVAS_COLOR_DEFAULT,
                    CANVAS_ATTR_BOLD);
    } else if (st->message[0]) {
        int col = st->message_error ? u->theme.error : u->theme.message;
        unsigned attr = st->message_error ? CANVAS_ATTR_BOLD : 0;
        const char *m = st->message;
        int take = s->w;
        if (mrows == 2) { /* break the first row at a blank */
            const char *cut = skip_cells(m, s->w), *q = cut;
            while (q > m && *q != ' ')
                q--;
            if (q > m)
                take = canvas_utf8_len(m) - canvas_utf8_len(q);
        }
        canvas_text(c, 0, y, m, take, col, CANVAS_COLOR_DEFAULT, attr);
        if (mrows == 2) {
            m = skip_cells(m, take);
            while (*m == ' ')
                m++;
            canvas_text(c, 0, y + 1, m, s->w, col, CANVAS_COLOR_DEFAULT, attr);
        }
    } else {
        const char *hint = s->w >= 100
                               ? "? help  q quit  space pause  [ ] alpha  - + sigma  : prompt  "
                                 "Tab view  z zoom  p snapshot  < > speed"
                               : "? help  q quit  space pause  [ ] alpha  - + sigma  : prompt";
        canvas_text(c, 0, y, hint, s->w, u->theme.dim, CANVAS_COLOR_DEFAULT, 0);
    }
}

/* One row of the help as shown: a piece of a help line. */
struct help_row {
    const char *text;  /* start inside the line */
    int cells;         /* cells of it on this row */
    int indent;        /* blank cells before it (continuations) */
    int heading;
};

/* Wraps the help lines to iw cells: a line wider than that continues on
 * the next rows, broken at a blank, indented two past the line's own
 * indent.  Fills at most cap rows; returns how many there are. */
static int help_rows(int iw, struct help_row *out, int cap)
{
    int n = ui_help_count(), k = 0;
    if (iw < 8)
        iw = 8;
    for (int i = 0; i < n; i++) {
        const char *line = ui_help_line(i);
        int lead = 0;
        while (line[lead] == ' ')
            lead++;
        int indent = 0, heading = line[0] != ' ';
        const char *p = line;
        do {
            int room = iw - indent, len = canvas_utf8_len(p), take = len;
            if (len > room) {
                take = room;
                const char *cut = skip_cells(p, room);
                const char *q = cut;
                int back = 0;
                while (q > p && *q != ' ' && back < room / 2) {
                    q--;
                    back++;
                }
                if (q > p && *q == ' ')
                    take = room - back;
            }
            if (k < cap)
                out[k] = (struct help_row){p, take, indent, heading};
            k++;
            p = skip_cells(p, take);
            while (*p == ' ')
                p++;
            indent = lead + 2 < iw / 2 ? lead + 2 : 2;
        } while (*p);
    }
    return k;
}

/* The help box: as wide as the longest line allows, as tall as the screen
 * allows; what does not fit scrolls (u->help_top, clamped here; the page
 * height is kept for the page keys). */
static void help_overlay(struct ui *u, struct canvas *c, int w, int h)
{
    int n = ui_help_count();
    int maxlen = 0;
    for (int i = 0; i < n; i++) {
        int l = canvas_utf8_len(ui_help_line(i));
        if (l > maxlen)
            maxlen = l;
    }
    int boxw = maxlen + 4;
    if (boxw > w - 2)
        boxw = w - 2;
    int iw = boxw - 4;
    enum { HELP_ROWS_MAX = 512 };
    static struct help_row rowv[HELP_ROWS_MAX];
    int nr = help_rows(iw, rowv, HELP_ROWS_MAX);
    if (nr > HELP_ROWS_MAX)
        nr = HELP_ROWS_MAX;
    int boxh = nr + 3; /* top border, rows, footer, bottom border */
    if (boxh > h - 2)
        boxh = h - 2;
    int page = boxh - 3;
    if (page < 1)
        page = 1;
    u->help_page = page;
    if (u->help_top > nr - page)
        u->help_top = nr - page;
    if (u->help_top < 0)
        u->help_top = 0;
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
    canvas_text(c, bx + 2, by, " rattle keys ", boxw - 4, u->theme.focus, CANVAS_COLOR_DEFAULT,
                CANVAS_ATTR_BOLD);
    for (int k = 0; k < page && u->help_top + k < nr; k++) {
        const struct help_row *hr = &rowv[u->help_top + k];
        canvas_text(c, bx + 2 + hr->indent, by + 1 + k, hr->text, hr->cells,
                    hr->heading ? u->theme.focus : fg, CANVAS_COLOR_DEFAULT,
                    hr->heading ? CANVAS_ATTR_BOLD : 0);
    }
    char foot[128];
    if (nr > page)
        snprintf(foot, sizeof foot, "lines %d-%d of %d  %s PgUp PgDn Home End: scroll  q Esc: close",
                 u->help_top + 1, u->help_top + page < nr ? u->help_top + page : nr, nr,
                 bra ? "↑↓" : "up/down");
    else
        snprintf(foot, sizeof foot, "q, Esc or ?: close");
    canvas_text(c, bx + 2, by + boxh - 2, foot, iw, dim, CANVAS_COLOR_DEFAULT, 0);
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

/* Tells the views drawn in the last laid-out frame and not in this one
 * that they left the screen ("too small" frames draw none and count as
 * neither: a resize passing through a tiny size hides nothing). */
static void hide_views(struct ui *u)
{
    unsigned char now[UI_MAX_VIEWS] = {0};
    for (int i = 0; i < u->layout.npanes; i++)
        now[u->layout.panes[i].view] = 1;
    for (int i = 0; i < u->nviews; i++) {
        if (u->shown[i] && !now[i] && ui_view_table[i]->hide)
            ui_view_table[i]->hide(&u->ctx[i]);
        u->shown[i] = now[i];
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
    /* a message wider than the screen (a preset's caption) gets a second
     * row when the status leaves one */
    u->msg_rows = !u->st.prompt_active && canvas_utf8_len(u->st.message) > w &&
                          nrows < UI_MAX_STATUS_ROWS ? 2 : 1;
    ui_layout_compute(w, h, nrows + u->msg_rows - 1, u->dash, u->ndash, u->st.focus,
                      u->st.maximised, &u->layout);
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
    hide_views(u);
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

/* Keys while the help is shown: scrolling, and closing it (q closes the
 * help; it does not quit).  Any other key closes it too and does nothing
 * else. */
static enum ui_result ui_key_dispatch(struct ui *u, int key);

static enum ui_result help_key(struct ui *u, int key)
{
    int page = u->help_page > 1 ? u->help_page : 1;
    switch (key) {
    case UI_KEY_UP: case 'k': u->help_top--; return UI_REDRAW;
    case UI_KEY_DOWN: case 'j': case UI_KEY_ENTER: u->help_top++; return UI_REDRAW;
    case UI_KEY_PGUP: case 'b': u->help_top -= page; return UI_REDRAW;
    case UI_KEY_PGDN: case ' ': u->help_top += page; return UI_REDRAW;
    case UI_KEY_HOME: u->help_top = 0; return UI_REDRAW;
    case UI_KEY_END: u->help_top = 1 << 20; return UI_REDRAW;
    case UI_KEY_RESIZE: return UI_RELAYOUT;
    default:
        u->st.help = 0;
        return UI_REDRAW;
    }
}

enum ui_result ui_key(struct ui *u, int key)
{
    struct ui_state *st = &u->st;
    if (st->help && !st->prompt_active)
        return help_key(u, key);
    int was_help = st->help;
    int focus = st->focus, maxi = st->maximised;
    enum ui_result r = ui_key_dispatch(u, key);
    if (st->help && !was_help)
        u->help_top = 0; /* a fresh help starts at the top */
    /* a message (the echo of a prompt, a view's note) belongs to the view
     * it was given in: moving to another view drops it, a caption stays */
    if ((st->focus != focus || st->maximised != maxi) && !st->caption && !st->message_error &&
        !st->prompt_active)
        st->message[0] = '\0';
    return r;
}

static enum ui_result ui_key_dispatch(struct ui *u, int key)
{
    struct ui_state *st = &u->st;
    enum ui_result pr = ui_presets_key(st, u->ev, key); /* presets, tour, ramp */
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

int ui_jobs_started(const struct ui *u)
{
    int n = 0;
    for (int i = 0; i < u->nviews; i++)
        if (ui_view_table[i]->jobs_started)
            n += ui_view_table[i]->jobs_started(u->ctx[i].state);
    return n;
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
