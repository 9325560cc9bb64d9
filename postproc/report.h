/* Batch results as tables: batch.jsonl (solver/setup/batch.h) read into rows of named columns,
 * the derived anti-roll rate of `sim` spin sweeps, reference figures (e.g. the paper's) set
 * beside ours, and the Markdown report of `gyroflume report`. Reading and writing are done
 * through FILE* / text given by the caller.
 *
 * Columns by command:
 *   run: roll_off_deg, roll_on_deg (mean roll amplitude, gyro off / on), anti_roll_pct
 *        (100 (off - on) / off), precession_max_deg, gimbal_torque_rms_knm, hs_measured_m,
 *        roll_off_se_deg, roll_on_se_deg (standard errors of the mean amplitudes), cycles (the
 *        fewer roll cycles of the two runs)
 *   sim: roll_mean_deg, roll_sig_deg, roll_rms_deg, precession_max_deg, gimbal_torque_rms_knm,
 *        hs_measured_m, roll_mean_se_deg, cycles, and anti_roll_pct when gyro.spin_rpm is swept
 *        and includes 0: the member's mean amplitude against the spin-0 member with the same
 *        other values
 * Conditions of each run and sim member (what its figures rest on, stated beside every
 * comparison): the sea (result.sea), the duration, the transient and the record after it, the
 * roll cycles, the statistics flag and the hydro.h5 (result.files.hydro.path).
 *   bem, mesh: the numeric top-level members of the command's JSON (at most 10)
 * Reference file (tab-separated, '#' comments): key, value, column, reference, note; a value
 * "*" with reference "increasing" or "decreasing" checks the trend of the column along key. */
#ifndef GF_REPORT_H
#define GF_REPORT_H

#include <stdio.h>

#include "solver/base/status.h"

#define GF_REPORT_COL_MAX 16
#define GF_REPORT_KEY_MAX 8

typedef struct gf_report_row {
    long member;                       /* member number */
    char name[256];                    /* member name (its folder) */
    int ok;                            /* 1 if the member succeeded */
    char error[512];                   /* message of a failed member */
    char value_text[GF_REPORT_KEY_MAX][128]; /* swept values as text, per key */
    double value[GF_REPORT_KEY_MAX];   /* the same as numbers (NaN if not numeric) */
    double col[GF_REPORT_COL_MAX];     /* column values (NaN when missing) */
    char output[512];                  /* the member's output file, relative to the batch folder */
    char case_hash[72];                /* its case hash */
    /* conditions (run and sim; NaN or "" when the line does not say) */
    char spectrum[16];                 /* sea: "pm", "jonswap", "regular" */
    double hs, tp, heading;            /* m, s, deg */
    double duration_s, transient_s, record_s; /* the run, its transient, the record after it (s) */
    int cycles;                        /* roll cycles in the record (the fewer of run's two; -1: unknown) */
    char statistics[40];               /* the statistics flag ("ok", "few_cycles", ...) */
    char hydro[512];                   /* the hydro.h5 used */
} gf_report_row;

typedef struct gf_report {
    char command[16];                        /* sim | run | bem | mesh */
    int nkey;                                /* swept keys */
    char key[GF_REPORT_KEY_MAX][128];        /* their names (from the first line) */
    int ncol;                                /* result columns */
    char col[GF_REPORT_COL_MAX][48];         /* column names */
    int nrow;                                /* members (lines that parse; the last line of a member wins) */
    gf_report_row *row;                      /* [nrow], sorted by member */
} gf_report;

/* Parse the text of batch.jsonl. Lines that do not parse are skipped (crash mid-line). */
int gf_report_parse(const char *text, gf_report *r, gf_error *err);
void gf_report_release(gf_report *r);
/* Index of a column by name, -1 if absent. */
int gf_report_column(const gf_report *r, const char *name);

/* Write the Markdown report: the table of results, failed members, reference comparison
 * (reference text may be NULL) and the figure links given (paths as they should appear). */
int gf_report_write_markdown(FILE *out, const gf_report *r, const char *title, const char *reference_text,
                             const char *const *figures, int nfigures, const char *member_figure_dir);

#endif
