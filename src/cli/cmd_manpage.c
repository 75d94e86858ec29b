/* cmd_manpage.c: the hidden commands `rattle manpage` (rattle(1) in roff
 * on stdout) and `rattle completion bash|zsh` (a completion script on
 * stdout), both generated from the command tables (cli.h), the explorer's
 * key list (ui_help_line) and the view table, so they cannot drift from
 * --help.  `make install` writes them to rattle.1, rattle.bash and _rattle. */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "tui.h"
#include "tui_view.h"

const struct cli_command cli_cmd_manpage = {
    .name = "manpage",
    .summary = "the manual page rattle(1), roff on stdout",
    .synopsis = "",
    .description = "Writes the manual page rattle(1) (roff) to stdout, generated from the\n"
                   "same tables as every --help.  View it with: rattle manpage | man -l -\n",
    .size = sizeof(int),
    .exit_status = "0 ok; 1 stdout could not be written; 2 bad input.",
    .main = cli_manpage_main,
    .hidden = 1,
};

struct completion_args {
    int shell;
};
static const struct cli_choice shells[] = {{"bash", 0}, {"zsh", 1}, {0, 0}};
const struct cli_command cli_cmd_completion = {
    .name = "completion",
    .summary = "a bash or zsh completion script on stdout",
    .synopsis = "bash|zsh",
    .description = "Writes the completion script for the shell to stdout, generated from the\n"
                   "same tables as every --help.  bash: source it, or install it as\n"
                   "/usr/share/bash-completion/completions/rattle; zsh: install it as _rattle\n"
                   "in a directory of $fpath.\n",
    .size = sizeof(struct completion_args),
    .operands_max = 1,
    .operands = "SHELL",
    .exit_status = "0 ok; 1 stdout could not be written; 2 bad input.",
    .main = cli_completion_main,
    .hidden = 1,
};

/* ------------------------------------------------------------- roff */

/* Text as roff: backslashes and leading dots or quotes escaped, '-' as
 * the minus sign \-, which man pages use for options. */
static void roff_text(FILE *f, const char *s)
{
    int bol = 1;
    for (; *s; s++) {
        if (bol && (*s == '.' || *s == '\''))
            fputs("\\&", f);
        bol = *s == '\n';
        if (*s == '\\')
            fputs("\\e", f);
        else if (*s == '-')
            fputs("\\-", f);
        else
            fputc(*s, f);
    }
}

/* Multi-line text kept as written (no filling). */
static void roff_verbatim(FILE *f, const char *s)
{
    fputs(".nf\n", f);
    roff_text(f, s);
    if (*s && s[strlen(s) - 1] != '\n')
        fputc('\n', f);
    fputs(".fi\n", f);
}

/* What cmd->more prints, captured. */
static char *more_text(const struct cli_command *cmd)
{
    char *buf = 0;
    size_t n = 0;
    FILE *m = open_memstream(&buf, &n);
    if (!m)
        return 0;
    cmd->more(m);
    fclose(m);
    return buf;
}

static void man_option(FILE *f, const struct cli_opt *o, const char *prefix)
{
    if ((o->flags & CLI_HIDDEN) || o->type == CLI_REFUSE)
        return;
    fputs(".TP\n.B \\-\\-", f);
    roff_text(f, o->name);
    if (o->arg) {
        fputs(" \\fI", f);
        roff_text(f, o->arg);
        fputs("\\fR", f);
    }
    fputc('\n', f);
    (void)prefix;
    /* the --help line of the option, as cli_usage writes it */
    char *buf = 0;
    size_t n = 0;
    FILE *m = open_memstream(&buf, &n);
    if (!m)
        return;
    struct cli_opt one[2] = {*o, {0}};
    struct cli_command c = {.name = "x", .synopsis = "", .opts = one};
    cli_usage(m, &c);
    fclose(m);
    /* the line after "Options:\n", without the "  --name ARG" head */
    const char *p = strstr(buf, "Options:\n");
    if (p) {
        p += strlen("Options:\n");
        const char *end = strchr(p, '\n');
        const char *body = p + 20 <= end ? p + 20 : end;
        if (end && body < end && (size_t)(end - p) > 20 && p[19] == ' ' && p[2] == '-') {
            /* head fitted in 20 columns */
        } else if (end) { /* head on its own line: the text is the next line */
            body = end + 1 + 20;
            end = strchr(end + 1, '\n');
        }
        while (body && *body == ' ')
            body++;
        if (body && end && body < end) {
            char *line = strndup(body, (size_t)(end - body));
            if (line) {
                roff_text(f, line);
                free(line);
            }
        }
    }
    if (o->env) {
        fputs("; also from \\fB", f);
        roff_text(f, o->env);
        fputs("\\fR", f);
    }
    fputc('\n', f);
    free(buf);
}

static void man_command(FILE *f, const struct cli_command *c)
{
    int exp = !strcmp(c->name, "explore");
    fputs(".SS \"", f);
    if (exp)
        fputs("rattle [options], rattle explore [options]", f);
    else {
        fputs("rattle ", f);
        roff_text(f, c->name);
        fputc(' ', f);
        roff_text(f, c->synopsis);
    }
    fputs("\"\n", f);
    fputs(".PP\n", f);
    roff_text(f, c->summary);
    fputs(".\n", f);
    if (c->description)
        roff_verbatim(f, c->description);
    if (c->more && !exp) {
        char *t = more_text(c);
        if (t)
            roff_verbatim(f, t);
        free(t);
    }
    for (int i = 0; c->opts && c->opts[i].name; i++)
        man_option(f, &c->opts[i], c->name);
    fputs(".TP\n.B \\-h, \\-\\-help\nthis text\n", f);
    int any = 0;
    for (int j = 0; cli_common_opts[j].name; j++) {
        int taken = c->common & (1u << j);
        for (int i = 0; taken && c->opts && c->opts[i].name; i++)
            taken = strcmp(c->opts[i].name, cli_common_opts[j].name) != 0;
        if (taken && !any++)
            fputs(".PP\nand the model options (see \\fBMODEL OPTIONS\\fR):", f);
        if (taken) {
            fputs(" \\-\\-", f);
            roff_text(f, cli_common_opts[j].name);
        }
    }
    if (any)
        fputs(".\n", f);
    if (c->notes) {
        fputs(".PP\n", f);
        roff_verbatim(f, c->notes);
    }
    if (c->exit_status) {
        fputs(".PP\nExit status: ", f);
        roff_text(f, c->exit_status);
        fputc('\n', f);
    }
    if (c->examples) {
        fputs(".PP\nExamples:\n", f);
        roff_verbatim(f, c->examples);
    }
}

static const char man_files[] =
    "Output files (basin and merge \\-\\-out and \\-\\-csv, uncertainty \\-\\-csv,\n"
    "snapshot \\-\\-out, the explorer's p key) are written whole or not at all: a\n"
    "regular file through a temporary .NAME.tmp.XXXXXX in the target's directory,\n"
    "renamed over it at the end; a symbolic link is followed and its target\n"
    "written; a device, a FIFO, or \\- (stdout) is written through.  The same file\n"
    "given to two outputs is refused (exit 2).  A signal that ends the command\n"
    "removes the temporaries.\n";

static const char man_formats[] =
    "CSV: a header line, then one row per item, reals with 17 significant digits\n"
    "(orbit, flow, lyap \\-\\-series, basin \\-\\-csv, uncertainty), or the shortest\n"
    "text that reads back as the same double (bifurcation).\n"
    "JSON: one object on one line; numbers as the shortest text that reads back\n"
    "as the same double, null for a value that is not finite.\n"
    "PGM (P5) and PPM (P6): binary Netpbm, one pixel per cell, v0 to the right and\n"
    "tau0 upwards; PGM: A white, B black; PPM: A red, B blue, unresolved black.\n"
    "Snapshots: .txt (UTF\\-8 or ASCII text), .ans (text with ANSI colours), .svg.\n"
    "Basin tile files (rattle basin \\-\\-tile K/N \\-\\-out FILE), text, version 1:\n";

static const char man_tile[] =
    "    rattle-basin-tile 1\n"
    "    alpha A / beta B / gamma G / r R      one \"key value\" per line\n"
    "    width W / height H\n"
    "    v0 LO HI / tau0 LO HI / s0 S\n"
    "    max_impacts M / attr_samples N / attr_seed SEED\n"
    "    attractors N, then N lines \"attractor LABEL ID\"\n"
    "    tile K N / rows ROW0 ROWS / seconds T\n"
    "    cells\n"
    "    ROWS lines of WIDTH tokens CODE:IMPACTS separated by one space\n"
    "    end\n";

int cli_manpage_main(int argc, char **argv)
{
    struct cli_parsed pr;
    int dummy;
    int rc = cli_parse(&cli_cmd_manpage, argc, argv, &dummy, &pr);
    if (rc != CLI_CONTINUE)
        return rc;
    FILE *f = stdout;
    fprintf(f, ".TH RATTLE 1 \"\" \"rattle %s\" \"User Commands\"\n", RATTLE_VERSION);
    fputs(".SH NAME\nrattle \\- noise\\-induced basin hopping in Pfeiffer's gear\\-rattling "
          "model\n", f);
    fputs(".SH SYNOPSIS\n.B rattle\n[\\fIoptions\\fR]\n.br\n.B rattle\n\\fIcommand\\fR "
          "[\\fIoptions\\fR]\n.br\n.B rattle\n\\fIcommand\\fR \\-\\-help\n.br\n.B rattle\n"
          "\\-\\-version\n", f);
    fputs(".SH DESCRIPTION\nWith no command, \\fBrattle\\fR starts the explorer, a terminal "
          "program that iterates the impact map of a rattling gear pair live and draws it "
          "(time series, impact section, phase portrait, Lyapunov exponents, bifurcation "
          "diagram, basins, uncertainty exponent, hop statistics, hop onset).  The commands "
          "compute the same things headless and write CSV, JSON, images or text pictures.\n",
          f);
    fputs(".SH COMMANDS\n", f);
    for (size_t i = 0; cli_commands[i]; i++)
        man_command(f, cli_commands[i]);
    fputs(".SH MODEL OPTIONS\nThe commands that run the model take these (defaults: the "
          "paper's parameters and initial condition):\n", f);
    for (int j = 0; cli_common_opts[j].name; j++)
        man_option(f, &cli_common_opts[j], "");
    fputs(".SH KEYS\nThe explorer's keys (also shown by \\fB?\\fR in the explorer and by "
          "\\fBrattle explore \\-\\-help\\fR):\n.PP\n", f);
    {
        char *buf = 0;
        size_t n = 0;
        FILE *m = open_memstream(&buf, &n);
        if (m) {
            for (int i = 0; i < ui_help_count(); i++)
                fprintf(m, "%s\n", ui_help_line(i));
            fclose(m);
            roff_verbatim(f, buf);
            free(buf);
        }
    }
    fputs(".SH FILES\n", f);
    fputs(man_files, f);
    fputs(".SH FILE FORMATS\n", f);
    fputs(man_formats, f);
    roff_verbatim(f, man_tile);
    fputs(".PP\nA tile is checked on reading with the rules of the options that wrote it.\n", f);
    fputs(".SH EXIT STATUS\n.TP\n0\nsuccess\n.TP\n1\na run\\-time failure (a message on "
          "stderr): an orbit that ended early, an unwritable output, a full disk\n.TP\n2\nbad "
          "input: exactly one line on stderr naming the option, the value and what is "
          "allowed; nothing on stdout\n.TP\n128+N\nended by signal N (HUP, INT, TERM, QUIT): "
          "temporary files are removed\n", f);
    fputs(".SH ENVIRONMENT\n", f);
    for (size_t i = 0; cli_commands[i]; i++)
        for (int k = 0; cli_commands[i]->opts && cli_commands[i]->opts[k].name; k++) {
            const struct cli_opt *o = &cli_commands[i]->opts[k];
            if (!o->env)
                continue;
            fprintf(f, ".TP\n.B %s\n", o->env);
            fprintf(f, "as \\fB\\-\\-");
            roff_text(f, o->name);
            fprintf(f, "\\fR of the explorer%s (the option wins)\n",
                    o->type == CLI_FLAG ? ", when set and not 0" : "");
        }
    fputs(".TP\n.B NO_COLOR\nwhen set (to anything): no colour in the explorer, as "
          "\\fB\\-\\-depth none\\fR (https://no\\-color.org)\n", f);
    fputs(".TP\n.B LANG, LC_ALL, LC_CTYPE\na UTF\\-8 locale allows braille and Unicode; "
          "otherwise the explorer draws in ASCII\n", f);
    fputs(".SH SEE ALSO\nF. Pfeiffer, A. Kunert, \"Rattling models from deterministic to "
          "stochastic processes\", Nonlinear Dynamics 1 (1990) 63\\-74.\n", f);
    return cli_finish("manpage", 0);
}

/* ---------------------------------------------------------- completion */

/* The options of a command, one word each. */
static void option_words(FILE *f, const struct cli_command *c)
{
    for (int i = 0; c->opts && c->opts[i].name; i++)
        if (!(c->opts[i].flags & CLI_HIDDEN) && c->opts[i].type != CLI_REFUSE)
            fprintf(f, " --%s", c->opts[i].name);
    for (int j = 0; cli_common_opts[j].name; j++) {
        int taken = c->common & (1u << j);
        for (int i = 0; taken && c->opts && c->opts[i].name; i++)
            taken = strcmp(c->opts[i].name, cli_common_opts[j].name) != 0;
        if (taken)
            fprintf(f, " --%s", cli_common_opts[j].name);
    }
    fputs(" --help -h", f);
}

static void choice_words(FILE *f, const struct cli_opt *o)
{
    for (const struct cli_choice *ch = o->choices; ch && ch->name; ch++)
        fprintf(f, "%s%s", ch == o->choices ? "" : " ", ch->name);
}

static void view_words(FILE *f)
{
    fputs("dashboard", f);
    for (int i = 0; i < ui_view_count; i++)
        fprintf(f, " %s", ui_view_table[i]->name);
}

static void bash_script(FILE *f)
{
    fputs("# bash completion for rattle (generated by: rattle completion bash)\n"
          "_rattle()\n{\n"
          "    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}\n"
          "    local cmd=explore\n"
          "    if [ \"$COMP_CWORD\" -gt 1 ] && [ \"${COMP_WORDS[1]#-}\" = \"${COMP_WORDS[1]}\" ]; then\n"
          "        cmd=${COMP_WORDS[1]}\n    fi\n"
          "    case \"$cmd $prev\" in\n", f);
    for (size_t i = 0; cli_commands[i]; i++) {
        const struct cli_command *c = cli_commands[i];
        for (int k = 0; c->opts && c->opts[k].name; k++) {
            const struct cli_opt *o = &c->opts[k];
            if (o->type == CLI_CHOICE) {
                fprintf(f, "    \"%s --%s\") COMPREPLY=($(compgen -W \"", c->name, o->name);
                choice_words(f, o);
                fputs("\" -- \"$cur\")); return ;;\n", f);
            } else if (o->type == CLI_OUTPUT) {
                fprintf(f, "    \"%s --%s\") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n",
                        c->name, o->name);
            } else if (o->type == CLI_DIR) {
                fprintf(f, "    \"%s --%s\") COMPREPLY=($(compgen -d -- \"$cur\")); return ;;\n",
                        c->name, o->name);
            } else if (o->type != CLI_FLAG && o->type != CLI_REFUSE) {
                fprintf(f, "    \"%s --%s\") return ;;\n", c->name, o->name);
            }
        }
    }
    fputs("    *\" --\"*) case \"$prev\" in --alpha|--beta|--gamma|--r|--sigma|--seed|--s0|"
          "--v0|--tau0) return ;; esac ;;\n    esac\n", f);
    fputs("    local words\n    case \"$cmd\" in\n", f);
    for (size_t i = 0; cli_commands[i]; i++) {
        const struct cli_command *c = cli_commands[i];
        fprintf(f, "    %s) words=\"", c->name);
        option_words(f, c);
        fputs("\" ;;\n", f);
    }
    fputs("    *) return ;;\n    esac\n", f);
    fputs("    if [ \"$COMP_CWORD\" -eq 1 ] && [ \"${cur#-}\" = \"$cur\" ]; then\n"
          "        COMPREPLY=($(compgen -W \"", f);
    for (size_t i = 0; cli_commands[i]; i++)
        if (!cli_commands[i]->hidden)
            fprintf(f, "%s%s", i ? " " : "", cli_commands[i]->name);
    fputs("\" -- \"$cur\"))\n        return\n    fi\n", f);
    fputs("    if [ \"${cur#-}\" = \"$cur\" ]; then\n        case \"$cmd\" in\n", f);
    fputs("        merge) COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n", f);
    fputs("        snapshot) COMPREPLY=($(compgen -W \"", f);
    view_words(f);
    fputs("\" -- \"$cur\")); return ;;\n", f);
    fputs("        completion) COMPREPLY=($(compgen -W \"bash zsh\" -- \"$cur\")); return ;;\n"
          "        esac\n    fi\n", f);
    fputs("    COMPREPLY=($(compgen -W \"$words\" -- \"$cur\"))\n}\n"
          "complete -F _rattle rattle\n", f);
}

/* zsh's _arguments spec text: no brackets, colons or quotes inside. */
static void zsh_clean(FILE *f, const char *s, size_t max)
{
    for (size_t i = 0; s && s[i] && i < max; i++) {
        char ch = s[i];
        if (ch == '[' || ch == ']')
            ch = ch == '[' ? '(' : ')';
        else if (ch == ':' || ch == '\'' || ch == '\\' || ch == '`' || ch == '$')
            ch = ' ';
        fputc(ch, f);
    }
}

static void zsh_option(FILE *f, const struct cli_opt *o)
{
    if ((o->flags & CLI_HIDDEN) || o->type == CLI_REFUSE)
        return;
    fprintf(f, "        '--%s[", o->name);
    zsh_clean(f, o->help, 70);
    fputc(']', f);
    if (o->type != CLI_FLAG) {
        fputc(':', f);
        zsh_clean(f, o->arg ? o->arg : "value", 20);
        fputc(':', f);
        if (o->type == CLI_CHOICE) {
            fputc('(', f);
            choice_words(f, o);
            fputc(')', f);
        } else if (o->type == CLI_OUTPUT) {
            fputs("_files", f);
        } else if (o->type == CLI_DIR) {
            fputs("_files -/", f);
        } else {
            fputc(' ', f);
        }
    }
    fputs("' \\\n", f);
}

static void zsh_script(FILE *f)
{
    fputs("#compdef rattle\n# zsh completion for rattle (generated by: rattle completion zsh)\n"
          "_rattle() {\n    local -a commands\n    commands=(\n", f);
    for (size_t i = 0; cli_commands[i]; i++)
        if (!cli_commands[i]->hidden) {
            fprintf(f, "        '%s:", cli_commands[i]->name);
            zsh_clean(f, cli_commands[i]->summary, 70);
            fputs("'\n", f);
        }
    fputs("    )\n", f);
    fputs("    if (( CURRENT == 2 )) && [[ $words[2] != -* ]]; then\n"
          "        _describe -t commands 'rattle command' commands\n        return\n    fi\n"
          "    local cmd=explore\n    [[ $words[2] != -* ]] && cmd=$words[2]\n"
          "    case $cmd in\n", f);
    for (size_t i = 0; cli_commands[i]; i++) {
        const struct cli_command *c = cli_commands[i];
        fprintf(f, "    %s)\n", c->name);
        fprintf(f, "        %s_arguments -s \\\n", strcmp(c->name, "explore") ? "shift words; (( CURRENT-- )); " : "");
        for (int k = 0; c->opts && c->opts[k].name; k++)
            zsh_option(f, &c->opts[k]);
        for (int j = 0; cli_common_opts[j].name; j++) {
            int taken = c->common & (1u << j);
            for (int k = 0; taken && c->opts && c->opts[k].name; k++)
                taken = strcmp(c->opts[k].name, cli_common_opts[j].name) != 0;
            if (taken)
                zsh_option(f, &cli_common_opts[j]);
        }
        fputs("        '(- *)'{-h,--help}'[show the help]'", f);
        if (!strcmp(c->name, "merge"))
            fputs(" \\\n        '*:tile file:_files'", f);
        else if (!strcmp(c->name, "snapshot")) {
            fputs(" \\\n        '1:view:(", f);
            view_words(f);
            fputs(")'", f);
        } else if (!strcmp(c->name, "completion"))
            fputs(" \\\n        '1:shell:(bash zsh)'", f);
        fputs("\n        ;;\n", f);
    }
    fputs("    esac\n}\n_rattle \"$@\"\n", f);
}

int cli_completion_main(int argc, char **argv)
{
    struct completion_args a;
    struct cli_parsed pr;
    int rc = cli_parse(&cli_cmd_completion, argc, argv, &a, &pr);
    if (rc != CLI_CONTINUE)
        return rc;
    if (pr.noperands != 1)
        return cli_bad("completion", "missing SHELL (allowed: bash, zsh)");
    const char *sh = pr.operands[0];
    int k = -1;
    for (int i = 0; shells[i].name; i++)
        if (!strcmp(sh, shells[i].name))
            k = shells[i].value;
    if (k < 0)
        return cli_bad("completion", "unknown shell '%s' (allowed: bash, zsh)", sh);
    if (k == 0)
        bash_script(stdout);
    else
        zsh_script(stdout);
    return cli_finish("completion", 0);
}
