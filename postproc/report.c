#include "postproc/report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/json_read.h"

typedef struct coldef {
    const char *name;
    const char *path;
    double scale;
} coldef;

static const coldef run_cols[] = {
    {"roll_off_deg", "result.gyro_off.roll_mean_amplitude_deg", 1},
    {"roll_on_deg", "result.gyro_on.roll_mean_amplitude_deg", 1},
    {"anti_roll_pct", "result.anti_roll_rate", 100},
    {"precession_max_deg", "result.gyro_on.precession_max_deg", 1},
    {"gimbal_torque_rms_knm", "result.gyro_on.gimbal_torque_rms", 1e-3},
    {"hs_measured_m", "result.gyro_on.wave_hs_measured", 1},
    {"roll_off_se_deg", "result.gyro_off.roll_mean_amplitude_se_deg", 1},
    {"roll_on_se_deg", "result.gyro_on.roll_mean_amplitude_se_deg", 1},
    {"cycles", NULL, 1}, /* the fewer of gyro_off.roll_cycles and gyro_on.roll_cycles */
    {NULL, NULL, 0},
};
static const coldef sim_cols[] = {
    {"roll_mean_deg", "result.roll_mean_amplitude_deg", 1},
    {"roll_sig_deg", "result.roll_significant_amplitude_deg", 1},
    {"roll_rms_deg", "result.roll_rms_deg", 1},
    {"precession_max_deg", "result.precession_max_deg", 1},
    {"gimbal_torque_rms_knm", "result.gimbal_torque_rms", 1e-3},
    {"hs_measured_m", "result.wave_hs_measured", 1},
    {"roll_mean_se_deg", "result.roll_mean_amplitude_se_deg", 1},
    {"cycles", NULL, 1},
    {NULL, NULL, 0},
};

/* The conditions of a run or sim member's line: sea, durations, cycles, flag, hydro.h5. */
static void parse_conditions(const gf_jv *v, int run, gf_report_row *row)
{
    const char *sp = gf_jv_string_at(v, "result.sea.spectrum"), *h = gf_jv_string_at(v, "result.files.hydro.path");
    snprintf(row->spectrum, sizeof row->spectrum, "%s", sp ? sp : "");
    snprintf(row->hydro, sizeof row->hydro, "%s", h ? h : "");
    row->hs = gf_jv_number_at(v, "result.sea.hs");
    row->tp = gf_jv_number_at(v, "result.sea.tp");
    row->heading = gf_jv_number_at(v, "result.sea.heading");
    row->duration_s = gf_jv_number_at(v, "result.duration_s");
    const char *on = run ? "result.gyro_on." : "result.";
    char path[64];
    snprintf(path, sizeof path, "%stransient_s", on);
    row->transient_s = gf_jv_number_at(v, path);
    snprintf(path, sizeof path, "%srecord_s", on);
    row->record_s = gf_jv_number_at(v, path);
    snprintf(path, sizeof path, "%sroll_cycles", on);
    double cyc = gf_jv_number_at(v, path);
    if (run) {
        double off = gf_jv_number_at(v, "result.gyro_off.roll_cycles");
        if (isfinite(off) && (!isfinite(cyc) || off < cyc))
            cyc = off;
    }
    row->cycles = isfinite(cyc) ? (int)cyc : -1;
    /* the batch line's flag, else the runs' own */
    const char *st = gf_jv_string_at(v, "statistics");
    const char *runs[2] = {run ? "result.gyro_off.statistics" : "result.statistics", "result.gyro_on.statistics"};
    for (int k = 0; st == NULL && k < 1 + run; k++)
        st = gf_jv_string_at(v, runs[k]);
    for (int k = 0; run && k < 2; k++) { /* a flag other than ok wins */
        const char *f = gf_jv_string_at(v, runs[k]);
        if (f && strcmp(f, "ok") != 0 && (st == NULL || strcmp(st, "ok") == 0))
            st = f;
    }
    snprintf(row->statistics, sizeof row->statistics, "%s", st ? st : "");
}

static double to_number(const char *s)
{
    char *end;
    double v = strtod(s, &end);
    return end != s && *end == '\0' ? v : NAN;
}

static int cmp_member(const void *a, const void *b)
{
    const gf_report_row *x = a, *y = b;
    return x->member < y->member ? -1 : x->member > y->member;
}

int gf_report_column(const gf_report *r, const char *name)
{
    for (int k = 0; k < r->ncol; k++)
        if (strcmp(r->col[k], name) == 0)
            return k;
    return -1;
}

/* anti_roll_pct of a sim spin sweep against the spin-0 member with the same other values */
static void derive_anti_roll(gf_report *r)
{
    int ks = -1;
    for (int k = 0; k < r->nkey; k++)
        if (strcmp(r->key[k], "gyro.spin_rpm") == 0)
            ks = k;
    int cm = gf_report_column(r, "roll_mean_deg");
    if (ks < 0 || cm < 0 || r->ncol >= GF_REPORT_COL_MAX)
        return;
    int have_zero = 0;
    for (int i = 0; i < r->nrow; i++)
        have_zero |= r->row[i].value[ks] == 0;
    if (!have_zero)
        return;
    int ca = r->ncol++;
    snprintf(r->col[ca], sizeof r->col[ca], "anti_roll_pct");
    for (int i = 0; i < r->nrow; i++) {
        r->row[i].col[ca] = NAN;
        for (int z = 0; z < r->nrow; z++) {
            if (r->row[z].value[ks] != 0 || !r->row[z].ok)
                continue;
            int same = 1;
            for (int k = 0; k < r->nkey; k++)
                if (k != ks && strcmp(r->row[z].value_text[k], r->row[i].value_text[k]) != 0)
                    same = 0;
            double off = r->row[z].col[cm], on = r->row[i].col[cm];
            if (same && off > 0)
                r->row[i].col[ca] = 100 * (off - on) / off;
        }
    }
}

int gf_report_parse(const char *text, gf_report *r, gf_error *err)
{
    memset(r, 0, sizeof *r);
    int cap = 0;
    const char *s = text;
    char *line = NULL;
    size_t linecap = 0;
    int rc = GF_OK;
    while (s && *s && rc == GF_OK) {
        const char *nl = strchr(s, '\n');
        size_t n = nl ? (size_t)(nl - s) : strlen(s);
        if (n + 1 > linecap) {
            char *t = realloc(line, n + 1);
            if (t == NULL) {
                rc = GF_ERROR(err, GF_ENOMEM, "report: no memory");
                break;
            }
            line = t;
            linecap = n + 1;
        }
        memcpy(line, s, n);
        line[n] = '\0';
        s = nl ? nl + 1 : NULL;
        gf_jv *v = NULL;
        gf_error perr = {0};
        if (n == 0 || gf_jv_parse(line, &v, &perr) != GF_OK)
            continue;
        const char *name = gf_jv_string_at(v, "name"), *cmd = gf_jv_string_at(v, "command");
        double member = gf_jv_number_at(v, "member");
        const gf_jv *ov = gf_jv_get(v, "overrides");
        if (name == NULL || cmd == NULL || !isfinite(member) || ov == NULL || ov->type != GF_JV_OBJECT) {
            gf_jv_free(&v);
            continue;
        }
        if (r->command[0] == '\0') {
            snprintf(r->command, sizeof r->command, "%s", cmd);
            r->nkey = ov->n < GF_REPORT_KEY_MAX ? ov->n : GF_REPORT_KEY_MAX;
            for (int k = 0; k < r->nkey; k++)
                snprintf(r->key[k], sizeof r->key[k], "%s", ov->keys[k]);
        }
        /* the last line of a member wins (a resumed batch rewrites its file, but be safe) */
        gf_report_row *row = NULL;
        for (int i = 0; i < r->nrow; i++)
            if (r->row[i].member == (long)member)
                row = &r->row[i];
        if (row == NULL) {
            if (r->nrow == cap) {
                cap = cap ? 2 * cap : 64;
                gf_report_row *t = realloc(r->row, sizeof *t * (size_t)cap);
                if (t == NULL) {
                    gf_jv_free(&v);
                    rc = GF_ERROR(err, GF_ENOMEM, "report: no memory");
                    break;
                }
                r->row = t;
            }
            row = &r->row[r->nrow++];
        }
        memset(row, 0, sizeof *row);
        row->member = (long)member;
        snprintf(row->name, sizeof row->name, "%s", name);
        const gf_jv *ok = gf_jv_get(v, "ok");
        row->ok = ok && ok->type == GF_JV_BOOL && ok->number == 1;
        const char *e = gf_jv_string_at(v, "error");
        snprintf(row->error, sizeof row->error, "%s", e ? e : "");
        const char *o = gf_jv_string_at(v, "output"), *h = gf_jv_string_at(v, "case_hash");
        snprintf(row->output, sizeof row->output, "%s", o ? o : "");
        snprintf(row->case_hash, sizeof row->case_hash, "%s", h ? h : "");
        for (int k = 0; k < r->nkey; k++) {
            const gf_jv *x = gf_jv_get(ov, r->key[k]);
            snprintf(row->value_text[k], sizeof row->value_text[k], "%s",
                     x && x->type == GF_JV_STRING ? x->string : "");
            row->value[k] = to_number(row->value_text[k]);
        }
        for (int c = 0; c < GF_REPORT_COL_MAX; c++)
            row->col[c] = NAN;
        const int is_run = strcmp(r->command, "run") == 0;
        const coldef *defs = is_run ? run_cols : strcmp(r->command, "sim") == 0 ? sim_cols : NULL;
        row->cycles = -1;
        row->hs = row->tp = row->heading = row->duration_s = row->transient_s = row->record_s = NAN;
        if (defs) {
            parse_conditions(v, is_run, row);
            r->ncol = 0;
            for (int c = 0; defs[c].name; c++) {
                snprintf(r->col[c], sizeof r->col[c], "%s", defs[c].name);
                row->col[c] = defs[c].path ? gf_jv_number_at(v, defs[c].path) * defs[c].scale
                            : row->cycles >= 0 ? row->cycles : NAN;
                r->ncol++;
            }
        } else {
            const gf_jv *res = gf_jv_get(v, "result");
            for (int q = 0; res && res->type == GF_JV_OBJECT && q < res->n; q++) {
                if (res->items[q].type != GF_JV_NUMBER)
                    continue;
                int c = gf_report_column(r, res->keys[q]);
                if (c < 0 && r->ncol < 10) {
                    c = r->ncol++;
                    snprintf(r->col[c], sizeof r->col[c], "%.47s", res->keys[q]);
                }
                if (c >= 0)
                    row->col[c] = res->items[q].number;
            }
        }
        gf_jv_free(&v);
    }
    free(line);
    if (rc) {
        gf_report_release(r);
        return rc;
    }
    if (r->nrow == 0)
        return GF_ERROR(err, GF_EPARSE, "report: no member lines (is this a batch.jsonl?)");
    qsort(r->row, (size_t)r->nrow, sizeof r->row[0], cmp_member);
    if (strcmp(r->command, "sim") == 0)
        derive_anti_roll(r);
    return GF_OK;
}

void gf_report_release(gf_report *r)
{
    free(r->row);
    memset(r, 0, sizeof *r);
}

static void cell(FILE *out, double v)
{
    if (isfinite(v))
        fprintf(out, " %.4g |", v);
    else
        fprintf(out, " – |");
}

static const char *spectrum_name(const char *s)
{
    return !strcmp(s, "pm") ? "PM" : !strcmp(s, "jonswap") ? "JONSWAP" : !strcmp(s, "regular") ? "regular wave" : s;
}

/* The sea, the durations and the hydro.h5 of a member ("" when its line says none). */
static void conditions_common(const gf_report_row *row, char *buf, size_t n)
{
    buf[0] = '\0';
    if (!row->spectrum[0] && !isfinite(row->duration_s) && !row->hydro[0])
        return;
    size_t u = 0;
#define PUT(...) (u += (size_t)snprintf(buf + u, u < n ? n - u : 0, __VA_ARGS__))
    if (row->spectrum[0]) {
        PUT("%s %s %.4g m, T%s %.4g s", spectrum_name(row->spectrum), strcmp(row->spectrum, "regular") ? "Hs" : "H",
            row->hs, strcmp(row->spectrum, "regular") ? "p" : "", row->tp);
        if (isfinite(row->heading))
            PUT(", heading %.4g deg", row->heading);
        PUT("; ");
    }
    if (isfinite(row->duration_s))
        PUT("%.6g s, transient %.6g s; ", row->duration_s, row->transient_s);
    PUT("hydro.h5 `%s`", row->hydro[0] ? row->hydro : "?");
#undef PUT
}

/* The conditions of one member: the common part and its roll cycles (and a flag other than ok). */
static void conditions_text(const gf_report_row *row, char *buf, size_t n)
{
    char common[900];
    conditions_common(row, common, sizeof common);
    if (!common[0]) {
        snprintf(buf, n, "–");
        return;
    }
    size_t u = (size_t)snprintf(buf, n, "%s", common);
    if (row->cycles >= 0 && u < n)
        u += (size_t)snprintf(buf + u, n - u, "; %d roll cycles", row->cycles);
    if (row->statistics[0] && strcmp(row->statistics, "ok") != 0 && u < n)
        snprintf(buf + u, n - u, " (**%s**)", row->statistics);
}

/* The conditions the successful members share (into buf, "" when they differ), the fewest cycles. */
static void conditions_shared(const gf_report *r, char *buf, size_t n, int *min_cycles)
{
    buf[0] = '\0';
    *min_cycles = -1;
    int first = 1;
    char t[900];
    for (int i = 0; i < r->nrow; i++) {
        if (!r->row[i].ok)
            continue;
        conditions_common(&r->row[i], t, sizeof t);
        if (first)
            snprintf(buf, n, "%s", t);
        else if (strcmp(buf, t) != 0)
            buf[0] = '\0';
        first = 0;
        if (r->row[i].cycles >= 0 && (*min_cycles < 0 || r->row[i].cycles < *min_cycles))
            *min_cycles = r->row[i].cycles;
    }
    if (first || !buf[0])
        buf[0] = '\0';
}

/* The conditions of every run or sim member. */
static void write_conditions(FILE *out, const gf_report *r)
{
    fprintf(out, "\n## Conditions\n\nWhat each member's figures rest on: the sea, the simulated time and the "
                 "transient the statistics skip, the record after it and the roll cycles in it (the statistics flag "
                 "says when there are fewer than 50, or none), and the hydro.h5.\n\n"
                 "| member | sea | duration (s) | transient (s) | record (s) | roll cycles | statistics | hydro.h5 |\n"
                 "|---|---|---:|---:|---:|---:|---|---|\n");
    for (int i = 0; i < r->nrow; i++) {
        const gf_report_row *row = &r->row[i];
        if (!row->ok) {
            fprintf(out, "| %s | failed | – | – | – | – | – | – |\n", row->name);
            continue;
        }
        fprintf(out, "| %s |", row->name);
        if (row->spectrum[0]) {
            fprintf(out, " %s %s %.4g m, T%s %.4g s", spectrum_name(row->spectrum),
                    strcmp(row->spectrum, "regular") ? "Hs" : "H", row->hs, strcmp(row->spectrum, "regular") ? "p" : "",
                    row->tp);
            if (isfinite(row->heading))
                fprintf(out, ", %.4g deg", row->heading);
            fprintf(out, " |");
        } else {
            fprintf(out, " – |");
        }
        cell(out, row->duration_s);
        cell(out, row->transient_s);
        cell(out, row->record_s);
        if (row->cycles >= 0)
            fprintf(out, " %d |", row->cycles);
        else
            fprintf(out, " – |");
        fprintf(out, " %s | %s%s%s |\n", row->statistics[0] ? row->statistics : "–", row->hydro[0] ? "`" : "",
                row->hydro[0] ? row->hydro : "–", row->hydro[0] ? "`" : "");
    }
}

/* The reference section: one table row per reference line that matches members, each with the
 * conditions of ours. */
static void write_reference(FILE *out, const gf_report *r, const char *ref)
{
    char shared[900];
    int min_cycles = -1;
    conditions_shared(r, shared, sizeof shared, &min_cycles);
    fprintf(out, "\n## Against the reference\n\n");
    if (shared[0])
        fprintf(out, "Ours: %s; at least %d roll cycles per run (section Conditions).\n\n", shared, min_cycles);
    else
        fprintf(out, "Ours: the conditions of each member are in the last column (sea, duration, transient, roll "
                     "cycles, hydro.h5; section Conditions).\n\n");
    fprintf(out, "| key | value | quantity | ours | reference | difference | note | our conditions |\n"
                 "|---|---|---|---|---|---|---|---|\n");
    const char *s = ref;
    char line[1024];
    int any = 0;
    while (s && *s) {
        const char *nl = strchr(s, '\n');
        size_t n = nl ? (size_t)(nl - s) : strlen(s);
        if (n >= sizeof line)
            n = sizeof line - 1;
        memcpy(line, s, n);
        line[n] = '\0';
        s = nl ? nl + 1 : NULL;
        if (line[0] == '#' || line[0] == '\0')
            continue;
        char *f[5] = {0};
        int nf = 0;
        for (char *p = line, *tab; nf < 5 && p; p = tab ? tab + 1 : NULL) {
            tab = strchr(p, '\t');
            if (tab)
                *tab = '\0';
            f[nf++] = p;
        }
        if (nf < 4)
            continue;
        const char *note = nf > 4 ? f[4] : "";
        int k = -1, c = gf_report_column(r, f[2]);
        for (int q = 0; q < r->nkey; q++)
            if (strcmp(r->key[q], f[0]) == 0)
                k = q;
        if (k < 0 || c < 0)
            continue;
        if (strcmp(f[1], "*") == 0) {
            /* trend along key over the successful members, in order of the key's value */
            int inc = 1, dec = 1, npts = 0;
            double prev = NAN, pk = -INFINITY;
            char ours[512] = "";
            size_t used = 0;
            for (int pass = 0; pass < r->nrow; pass++) {
                /* next member by increasing key value (members of other sweeps mixed in: first occurrence) */
                int best = -1;
                for (int i = 0; i < r->nrow; i++)
                    if (r->row[i].ok && isfinite(r->row[i].col[c]) && r->row[i].value[k] > pk &&
                        (best < 0 || r->row[i].value[k] < r->row[best].value[k]))
                        best = i;
                if (best < 0)
                    break;
                pk = r->row[best].value[k];
                double v = r->row[best].col[c];
                if (npts++ > 0) {
                    inc &= v > prev;
                    dec &= v < prev;
                }
                prev = v;
                used += (size_t)snprintf(ours + used, used < sizeof ours ? sizeof ours - used : 0, "%s%.3g",
                                         npts > 1 ? " → " : "", v);
            }
            const char *got = npts < 2 ? "too few points" : inc ? "increasing" : dec ? "decreasing" : "not monotone";
            fprintf(out, "| %s | all | %s | %s (%s) | %s | %s | %s | %s |\n", f[0], f[2], npts ? ours : "–", got, f[3],
                    npts < 2 ? "–" : strcmp(got, f[3]) == 0 ? "same trend" : "**different trend**", note,
                    shared[0] ? "as above" : "per member (section Conditions)");
            any = 1;
            continue;
        }
        double want = to_number(f[1]), ref_v = to_number(f[3]);
        for (int i = 0; i < r->nrow; i++) {
            const gf_report_row *row = &r->row[i];
            int match = isfinite(want) ? row->value[k] == want : strcmp(row->value_text[k], f[1]) == 0;
            if (!match)
                continue;
            fprintf(out, "| %s | %s | %s |", f[0], f[1], f[2]);
            cell(out, row->col[c]);
            fprintf(out, " %s |", f[3]);
            if (isfinite(ref_v) && isfinite(row->col[c]) && ref_v != 0)
                fprintf(out, " %+.1f %% |", 100 * (row->col[c] - ref_v) / fabs(ref_v));
            else
                fprintf(out, " – |");
            char cond[1200];
            conditions_text(row, cond, sizeof cond);
            fprintf(out, " %s%s%s | %s |\n", note, r->nkey > 1 ? "; member " : "", r->nkey > 1 ? row->name : "", cond);
            any = 1;
        }
    }
    if (!any)
        fprintf(out, "| – | – | – | – | – | – | no reference line matches this batch | – |\n");
}

int gf_report_write_markdown(FILE *out, const gf_report *r, const char *title, const char *reference_text,
                             const char *const *figures, int nfigures, const char *member_figure_dir)
{
    int nok = 0;
    for (int i = 0; i < r->nrow; i++)
        nok += r->row[i].ok;
    fprintf(out, "# %s\n\n", title && *title ? title : "gyroflume batch report");
    fprintf(out, "Command `%s`, %d members (%d succeeded, %d failed); swept:", r->command, r->nrow, nok, r->nrow - nok);
    for (int k = 0; k < r->nkey; k++)
        fprintf(out, "%s `%s`", k ? "," : "", r->key[k]);
    fprintf(out, ".\n\n");
    if (strcmp(r->command, "run") == 0 || strcmp(r->command, "sim") == 0)
        fprintf(out, "Roll amplitudes are the mean of the roll peaks of each half cycle after the transient (the "
                     "paper's average amplitude), with their standard errors (`_se_deg`, from the spread and the "
                     "correlation of successive peaks) and the roll cycles they rest on; anti-roll rate = 100 "
                     "(off - on) / off (its Eq. 14). The sea, durations and hydro.h5 of each member are under "
                     "Conditions.\n\n");
    fprintf(out, "## Results\n\n| member |");
    for (int k = 0; k < r->nkey; k++)
        fprintf(out, " %s |", r->key[k]);
    for (int c = 0; c < r->ncol; c++)
        fprintf(out, " %s |", r->col[c]);
    fprintf(out, "\n|---|");
    for (int k = 0; k < r->nkey + r->ncol; k++)
        fprintf(out, "---:|");
    fprintf(out, "\n");
    for (int i = 0; i < r->nrow; i++) {
        const gf_report_row *row = &r->row[i];
        fprintf(out, "| %s |", row->name);
        for (int k = 0; k < r->nkey; k++)
            fprintf(out, " %s |", row->value_text[k]);
        for (int c = 0; c < r->ncol; c++) {
            if (row->ok)
                cell(out, row->col[c]);
            else
                fprintf(out, " failed |");
        }
        fprintf(out, "\n");
    }
    if (nok < r->nrow) {
        fprintf(out, "\n## Failed members\n\n");
        for (int i = 0; i < r->nrow; i++)
            if (!r->row[i].ok)
                fprintf(out, "- `%s`: %s\n", r->row[i].name, r->row[i].error[0] ? r->row[i].error : "(no message)");
    }
    if (strcmp(r->command, "run") == 0 || strcmp(r->command, "sim") == 0)
        write_conditions(out, r);
    if (reference_text)
        write_reference(out, r, reference_text);
    if (nfigures > 0) {
        fprintf(out, "\n## Figures\n\n");
        for (int k = 0; k < nfigures; k++)
            fprintf(out, "![%s](%s)\n\n", figures[k], figures[k]);
    }
    if (member_figure_dir) {
        fprintf(out, "\n## Time series per member\n\n");
        for (int i = 0; i < r->nrow; i++)
            if (r->row[i].ok)
                fprintf(out, "- `%s`: [roll](%s%s/figures/roll.png), [precession](%s%s/figures/precession.png)\n",
                        r->row[i].name, member_figure_dir, r->row[i].name, member_figure_dir, r->row[i].name);
    }
    return ferror(out) ? GF_EIO : GF_OK;
}
