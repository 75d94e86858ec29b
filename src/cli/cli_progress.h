/* cli_progress: the progress report of long commands on stderr (CLI-private).
 * A bar with the time left when stderr is a terminal, plain lines
 * "label: done/total (x%), N s left" otherwise (at most every ~2 s, and the
 * last one once), nothing when quiet.  Use as a job_sink (jobs.h):
 *
 *     struct cli_progress p;
 *     cli_progress_init(&p, "basin", quiet);
 *     struct job_sink sink = {cli_progress_report, &p};
 *     ... run the job with &sink ...
 *     cli_progress_done(&p);
 */
#ifndef RATTLE_CLI_PROGRESS_H
#define RATTLE_CLI_PROGRESS_H

#include <stdint.h>

struct cli_progress {
    const char *label;
    int quiet, tty, printed;
    uint64_t last_done, last_total;
    double start, last;
};

void cli_progress_init(struct cli_progress *p, const char *label, int quiet);
/* report(ctx = struct cli_progress *, done, total): the job_sink callback;
 * a report repeating the previous (done, total) prints nothing. */
void cli_progress_report(void *ctx, uint64_t done, uint64_t total);
/* Ends the bar line (if any). */
void cli_progress_done(struct cli_progress *p);

#endif
