/* progress.c: the command line's progress report (cli_progress.h). */
#include "cli_progress.h"

#include <stdio.h>
#include <unistd.h>

#include "jobs.h"

#define PLAIN_EVERY_S 2.0 /* seconds between plain lines (logs stay short) */
#define BAR_WIDTH 40

void cli_progress_init(struct cli_progress *p, const char *label, int quiet)
{
    p->label = label;
    p->quiet = quiet;
    p->tty = isatty(2);
    p->printed = 0;
    p->last_done = p->last_total = 0;
    p->start = p->last = jobs_now();
}

void cli_progress_report(void *ctx, uint64_t done, uint64_t total)
{
    struct cli_progress *p = ctx;
    if (p->quiet || total == 0)
        return;
    if (p->printed && done == p->last_done && total == p->last_total)
        return;
    double t = jobs_now();
    double frac = (double)done / (double)total;
    double left = frac > 0 ? (t - p->start) * (1 - frac) / frac : 0;
    if (p->tty) {
        char bar[BAR_WIDTH + 1];
        int k = (int)(frac * BAR_WIDTH);
        for (int i = 0; i < BAR_WIDTH; i++)
            bar[i] = i < k ? '#' : '.';
        bar[BAR_WIDTH] = 0;
        fprintf(stderr, "\r%s [%s] %5.1f%%  %llu/%llu  %.0f s left ", p->label, bar, 100 * frac,
                (unsigned long long)done, (unsigned long long)total, left);
    } else if (t - p->last >= PLAIN_EVERY_S || done == total) {
        p->last = t;
        fprintf(stderr, "%s: %llu/%llu (%.1f%%), %.0f s left\n", p->label,
                (unsigned long long)done, (unsigned long long)total, 100 * frac, left);
    } else {
        return;
    }
    p->printed = 1;
    p->last_done = done;
    p->last_total = total;
}

void cli_progress_done(struct cli_progress *p)
{
    if (!p->quiet && p->tty && p->printed)
        fputc('\n', stderr);
}
