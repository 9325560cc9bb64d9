#include "postproc/plot.h"

#include "solver/base/output_file.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "solver/base/output_file.h"

extern char **environ;

int gf_plot_available(void)
{
    const char *path = getenv("PATH");
    if (path == NULL)
        return 0;
    char dir[4096];
    for (const char *p = path; *p;) {
        const char *c = strchr(p, ':');
        size_t n = c ? (size_t)(c - p) : strlen(p);
        if (n < sizeof dir - 10) {
            memcpy(dir, p, n);
            snprintf(dir + n, sizeof dir - n, "/gnuplot");
            if (access(dir, X_OK) == 0)
                return 1;
        }
        p += n + (c ? 1 : 0);
    }
    return 0;
}

/* gnuplot string: single quotes, a quote doubled. */
static void quoted(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'')
            fputc('\'', f);
        fputc(*s, f);
    }
    fputc('\'', f);
}

static void remove_tree(const char *dir, int nfiles)
{
    char p[4300];
    for (int k = 0; k < nfiles; k++) {
        snprintf(p, sizeof p, "%s/s%d.dat", dir, k);
        remove(p);
    }
    snprintf(p, sizeof p, "%s/plot.gp", dir);
    remove(p);
    snprintf(p, sizeof p, "%s/gnuplot.err", dir);
    remove(p);
    rmdir(dir);
}

/* gnuplot on script (its messages into errfile); out committed when it wrote a figure. */
static int run_gnuplot(const char *script, const char *errfile, gf_output *out, const char *path, gf_error *err)
{
    int rc = GF_OK;
    const char *tmpout = out->tmp;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, errfile, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    char *args[] = {"gnuplot", (char *)script, NULL};
    pid_t pid;
    int st = posix_spawnp(&pid, "gnuplot", &fa, NULL, args, environ);
    posix_spawn_file_actions_destroy(&fa);
    int status = 0;
    if (st != 0) {
        rc = GF_ERROR(err, GF_EUNSUPPORTED, "cannot run gnuplot (%s): install gnuplot-nox", strerror(st));
    } else if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        char msg[400] = "";
        FILE *e = fopen(errfile, "r");
        if (e) {
            size_t n = fread(msg, 1, sizeof msg - 1, e);
            msg[n] = '\0';
            fclose(e);
            for (char *c = msg; *c; c++)
                if (*c == '\n')
                    *c = ' ';
        }
        rc = GF_ERROR(err, GF_ELIB, "gnuplot failed on %s: %s", path, msg);
    } else {
        struct stat sb;
        if (stat(tmpout, &sb) != 0 || sb.st_size == 0)
            rc = GF_ERROR(err, GF_ELIB, "gnuplot wrote no figure for %s", path);
        else
            rc = gf_output_commit(out, err);
    }
    return rc;
}

/* One gnuplot run: a temporary folder with the script, gnuplot's errors and the data files
 * s0.dat, s1.dat ..., and the figure written to a temporary file published at the end. */
typedef struct plot_job {
    char dir[4096];     /* the temporary folder */
    char script[4300];  /* dir/plot.gp, open as gp */
    char errfile[4300]; /* dir/gnuplot.err */
    gf_output out;      /* the figure: gnuplot writes out.tmp, run_gnuplot publishes it */
    FILE *gp;           /* the script being written */
    int nfiles;         /* data files written in dir: s0.dat .. s<nfiles-1>.dat */
} plot_job;

/* The folder, the output and the open script for a figure at path; nothing left on failure. */
static int plot_job_begin(plot_job *j, const char *path, gf_error *err)
{
    const char *tmproot = getenv("TMPDIR");
    snprintf(j->dir, sizeof j->dir, "%s/gyroflume-plot.XXXXXX", tmproot && *tmproot ? tmproot : "/tmp");
    j->nfiles = 0;
    j->gp = NULL;
    if (mkdtemp(j->dir) == NULL)
        return GF_ERROR(err, GF_EIO, "cannot create a temporary folder %s: %s", j->dir, strerror(errno));
    int rc = gf_output_begin(path, &j->out, err);
    if (rc) {
        remove_tree(j->dir, 0);
        return rc;
    }
    snprintf(j->script, sizeof j->script, "%s/plot.gp", j->dir);
    snprintf(j->errfile, sizeof j->errfile, "%s/gnuplot.err", j->dir);
    j->gp = fopen(j->script, "w");
    if (j->gp == NULL) {
        remove_tree(j->dir, 0);
        gf_output_abort(&j->out);
        return GF_ERROR(err, GF_EIO, "cannot write %s", j->script);
    }
    return GF_OK;
}

/* Close the script and, when rc is GF_OK, run it and publish the figure; else (or when gnuplot
 * fails) the output is abandoned. The folder is removed either way. Returns the final status. */
static int plot_job_finish(plot_job *j, int rc, const char *path, gf_error *err)
{
    if (fclose(j->gp) != 0 && rc == GF_OK)
        rc = GF_ERROR(err, GF_EIO, "writing %s failed", j->script);
    if (rc == GF_OK)
        rc = run_gnuplot(j->script, j->errfile, &j->out, path, err);
    if (rc)
        gf_output_abort(&j->out);
    remove_tree(j->dir, j->nfiles);
    return rc;
}

int gf_plot_write(const gf_plot_figure *fig, const char *path, const char *format, gf_error *err)
{
    int svg = format && strcmp(format, "svg") == 0;
    if (format && !svg && strcmp(format, "png") != 0)
        return GF_ERROR(err, GF_EINVAL, "plot format '%s': expected png or svg", format);
    if (fig->npanel < 1 || fig->npanel > GF_PLOT_PANEL_MAX)
        return GF_ERROR(err, GF_EINVAL, "plot %s: %d panels (1..%d)", path, fig->npanel, GF_PLOT_PANEL_MAX);
    plot_job job;
    int rc = plot_job_begin(&job, path, err);
    if (rc)
        return rc;
    FILE *gp = job.gp;
    const char *dir = job.dir, *tmpout = job.out.tmp;
    char file[4300];
    int rows = fig->rows > 0 ? fig->rows : fig->npanel, cols = fig->cols > 0 ? fig->cols : 1;
    int width = fig->width > 0 ? fig->width : 1000 * (cols > 1 ? 1 : 1);
    int height = fig->height > 0 ? fig->height : 320 * rows + (fig->title[0] ? 40 : 0);
    if (svg)
        fprintf(gp, "set terminal svg size %d,%d dynamic enhanced font 'Sans,11' background rgb 'white'\n", width,
                height);
    else
        fprintf(gp, "set terminal pngcairo size %d,%d enhanced font 'Sans,10' background rgb 'white'\n", width,
                height);
    fprintf(gp, "set output ");
    quoted(gp, tmpout);
    /* the legend below the plot area (outside the data), wrapped into as many columns as fit */
    fprintf(gp, "\nset encoding utf8\nset grid lc rgb '#dddddd'\n"
                "set key outside below center horizontal Left reverse noopaque nobox spacing 1.1 samplen 2.5\n"
                "set datafile missing 'nan'\nset tics nomirror\n");
    if (fig->title[0]) {
        fprintf(gp, "set multiplot layout %d,%d title ", rows, cols);
        quoted(gp, fig->title);
        fprintf(gp, " font 'Sans,12'\n");
    } else {
        fprintf(gp, "set multiplot layout %d,%d\n", rows, cols);
    }
    for (int p = 0; p < fig->npanel && rc == GF_OK; p++) {
        const gf_plot_panel *pn = &fig->panel[p];
        fprintf(gp, "set title ");
        quoted(gp, pn->title);
        fprintf(gp, "\nset xlabel ");
        quoted(gp, pn->xlabel);
        fprintf(gp, "\nset ylabel ");
        quoted(gp, pn->ylabel);
        fprintf(gp, "\n%s\n", pn->logy ? "set logscale y" : "unset logscale y");
        fprintf(gp, "%s\n", pn->xzero ? "set xrange [0:*]" : "set xrange [*:*]");
        if (pn->yfixed)
            fprintf(gp, "set yrange [%.9g:%.9g]\n", pn->ymin, pn->ymax);
        else
            fprintf(gp, "set yrange [*:*]\n");
        /* the note on up to two lines (split at its first newline) */
        fprintf(gp, "unset label 2\nunset label 3\n");
        if (pn->note[0]) {
            char line[2][sizeof pn->note];
            const char *nl = strchr(pn->note, '\n');
            snprintf(line[0], sizeof line[0], "%.*s", nl ? (int)(nl - pn->note) : (int)strlen(pn->note), pn->note);
            snprintf(line[1], sizeof line[1], "%s", nl ? nl + 1 : "");
            for (int l = 0; l < 2 && line[l][0]; l++) {
                fprintf(gp, "set label %d ", 2 + l);
                quoted(gp, line[l]);
                fprintf(gp, " at graph 0.5, graph %.2f center front textcolor rgb '#aa0000' noenhanced\n",
                        0.70 - 0.08 * l);
            }
        }
        if (pn->nseries == 0) {
            fprintf(gp, "set label 1 'no data' at graph 0.5, graph 0.5 center\nplot [0:1][-1:1] 0 lc rgb 'white' notitle\n"
                        "unset label 1\n");
            continue;
        }
        fprintf(gp, "plot ");
        for (int s = 0; s < pn->nseries && rc == GF_OK; s++) {
            const gf_plot_series *se = &pn->series[s];
            snprintf(file, sizeof file, "%s/s%d.dat", dir, job.nfiles++);
            FILE *d = fopen(file, "w");
            if (d == NULL) {
                rc = GF_ERROR(err, GF_EIO, "cannot write %s", file);
                break;
            }
            long xs = se->xstride > 0 ? se->xstride : 1, ys = se->ystride > 0 ? se->ystride : 1;
            long y2s = se->y2stride > 0 ? se->y2stride : 1;
            for (long k = 0; k < se->n; k++) {
                fprintf(d, "%.9g %.9g", se->x[k * xs], se->y[k * ys]);
                if (se->y2)
                    fprintf(d, " %.9g", se->y2[k * y2s]);
                fputc('\n', d);
            }
            if (fclose(d) != 0)
                rc = GF_ERROR(err, GF_EIO, "writing %s failed", file);
            if (s)
                fprintf(gp, ", \\\n     ");
            quoted(gp, file);
            int lc = se->color > 0 ? se->color : s + 1;
            if (se->y2)
                fprintf(gp, " using 1:2:3 with filledcurves lc %d fs transparent solid 0.18 noborder ", lc);
            else if (se->marks)
                fprintf(gp, " using 1:2 with points pt 13 ps 2.0 lc %d ", lc);
            else
                fprintf(gp, " using 1:2 with %s lw 1.5 lc %d dt %d ", se->points ? "linespoints pt 7 ps 1.0" : "lines",
                        lc, se->dashed ? 2 : 1);
            if (se->title[0]) {
                fprintf(gp, "title ");
                quoted(gp, se->title);
                fprintf(gp, " noenhanced"); /* file names hold underscores */
            } else {
                fprintf(gp, "notitle");
            }
        }
        fprintf(gp, "\n");
    }
    fprintf(gp, "unset multiplot\nset output\n");
    return plot_job_finish(&job, rc, path, err);
}

int gf_plot_write_map(const gf_plot_map *m, const char *path, const char *format, gf_error *err)
{
    return gf_plot_write_maps(m, 1, "", path, format, err);
}

/* The palette, colour range and NaN background of map m over [lo, hi]. */
static void map_palette(FILE *gp, const gf_plot_map *m, double zl)
{
    double lo = m->palette == GF_PLOT_PALETTE_SEQUENTIAL ? 0.0 : -zl;
    if (m->palette == GF_PLOT_PALETTE_SEQUENTIAL) /* viridis at five stops */
        fprintf(gp, "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n");
    else if (m->palette == GF_PLOT_PALETTE_CYCLIC) /* red, yellow, blue, purple, red: the ends meet */
        fprintf(gp, "set palette defined (0 '#b2182b', 0.25 '#f1c232', 0.5 '#2166ac', 0.75 '#8e44ad', 1 '#b2182b')\n");
    else
        fprintf(gp, "set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')\n");
    fprintf(gp, "set cbrange [%.9g:%.9g]\n", lo, zl);
    fprintf(gp, "set object 1 rectangle from graph 0,0 to graph 1,1 behind fc rgb 'gray70' fs solid noborder\n");
}

int gf_plot_write_maps(const gf_plot_map *maps, int n, const char *title, const char *path, const char *format,
                       gf_error *err)
{
    int svg = format && strcmp(format, "svg") == 0;
    if (format && !svg && strcmp(format, "png") != 0)
        return GF_ERROR(err, GF_EINVAL, "plot format '%s': expected png or svg", format);
    if (n < 1 || n > GF_PLOT_PANEL_MAX)
        return GF_ERROR(err, GF_EINVAL, "map %s: %d maps (1..%d)", path, n, GF_PLOT_PANEL_MAX);
    for (int k = 0; k < n; k++)
        if (maps[k].nx < 2 || maps[k].ny < 2)
            return GF_ERROR(err, GF_EINVAL, "map %s: a grid of %d x %d points (at least 2 x 2)", path, maps[k].nx,
                            maps[k].ny);
    plot_job job;
    int rc = plot_job_begin(&job, path, err);
    if (rc)
        return rc;
    FILE *gp = job.gp;
    const char *dir = job.dir;
    int width = maps[0].width > 0 ? maps[0].width : 1000, height = maps[0].height > 0 ? maps[0].height : 600;
    if (svg)
        fprintf(gp, "set terminal svg size %d,%d dynamic enhanced font 'Sans,11' background rgb 'white'\n", width,
                height * n);
    else
        fprintf(gp, "set terminal pngcairo size %d,%d enhanced font 'Sans,10' background rgb 'white'\n", width,
                height * n);
    fprintf(gp, "set output ");
    quoted(gp, job.out.tmp);
    fprintf(gp, "\nset encoding utf8\nset view map\nset size ratio -1\nset tics nomirror out\n");
    if (n > 1 || (title && *title)) {
        fprintf(gp, "set multiplot layout %d,1", n);
        if (title && *title) {
            fprintf(gp, " title ");
            quoted(gp, title);
            fprintf(gp, " noenhanced");
        }
        fprintf(gp, "\n");
    }
    for (int k = 0; k < n && rc == GF_OK; k++) {
        const gf_plot_map *m = &maps[k];
        char grid[4300], lines[4300];
        snprintf(grid, sizeof grid, "%s/s%d.dat", dir, job.nfiles++);
        snprintf(lines, sizeof lines, "%s/s%d.dat", dir, job.nfiles++);
        FILE *d = fopen(grid, "w"), *l = fopen(lines, "w");
        if (!d || !l)
            rc = GF_ERROR(err, GF_EIO, "cannot write the temporary files of %s in %s", path, dir);
        double zmax = 0.0;
        for (long q = 0; rc == GF_OK && q < (long)m->nx * m->ny; q++)
            if (!isnan(m->z[q]))
                zmax = fmax(zmax, fabs(m->z[q]));
        double zl = m->zlim > 0.0 ? m->zlim : (zmax > 0.0 ? zmax : 1.0);
        for (int j = 0; rc == GF_OK && j < m->ny; j++) {
            for (int i = 0; i < m->nx; i++)
                fprintf(d, "%.9g %.9g %.9g\n", m->x[i], m->y[j], m->z[(long)j * m->nx + i]);
            fputc('\n', d);
        }
        for (long s = 0; rc == GF_OK && s < m->nseg; s++)
            fprintf(l, "%.9g %.9g\n%.9g %.9g\n\n", m->seg[4 * s], m->seg[4 * s + 1], m->seg[4 * s + 2],
                    m->seg[4 * s + 3]);
        if (d && fclose(d) != 0 && rc == GF_OK)
            rc = GF_ERROR(err, GF_EIO, "writing %s failed", grid);
        if (l && fclose(l) != 0 && rc == GF_OK)
            rc = GF_ERROR(err, GF_EIO, "writing %s failed", lines);
        if (rc)
            break;
        map_palette(gp, m, zl);
        fprintf(gp, "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\n", m->x[0], m->x[m->nx - 1], m->y[0],
                m->y[m->ny - 1]);
        fprintf(gp, "set title ");
        quoted(gp, m->title);
        fprintf(gp, " noenhanced\nset xlabel ");
        quoted(gp, m->xlabel);
        fprintf(gp, "\nset ylabel ");
        quoted(gp, m->ylabel);
        fprintf(gp, "\nset cblabel ");
        quoted(gp, m->cblabel);
        fprintf(gp, "\nplot ");
        quoted(gp, grid);
        fprintf(gp, " using 1:2:3 with image notitle");
        if (m->nseg > 0) {
            fprintf(gp, ", ");
            quoted(gp, lines);
            fprintf(gp, " using 1:2 with lines lw 2 lc rgb 'black' notitle");
        }
        fprintf(gp, "\n");
    }
    if (rc == GF_OK)
        fprintf(gp, "%sset output\n", n > 1 || (title && *title) ? "unset multiplot\n" : "");
    return plot_job_finish(&job, rc, path, err);
}

/* One CSV cell of text: quoted (quotes doubled) when it holds a comma, a quote or a newline. */
static void csv_text(FILE *f, const char *s)
{
    if (strpbrk(s, ",\"\n") == NULL) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static void csv_number(FILE *f, double v)
{
    if (isnan(v))
        fputs("nan", f);
    else if (isinf(v))
        fputs(v > 0 ? "inf" : "-inf", f);
    else
        fprintf(f, "%.17g", v);
}

int gf_plot_write_csv(const char *path, int ncol, const char *const *names, long nrow, const double *const *col,
                      const long *stride, const char *text_name, const char *const *text, gf_error *err)
{
    gf_output out;
    FILE *f = gf_output_fopen(path, &out, err);
    if (f == NULL)
        return err ? err->code : GF_EIO;
    if (text) {
        csv_text(f, text_name ? text_name : "source");
        if (ncol)
            fputc(',', f);
    }
    for (int c = 0; c < ncol; c++) {
        csv_text(f, names[c]);
        fputc(c + 1 < ncol ? ',' : '\n', f);
    }
    if (ncol == 0)
        fputc('\n', f);
    for (long r = 0; r < nrow; r++) {
        if (text) {
            csv_text(f, text[r]);
            if (ncol)
                fputc(',', f);
        }
        for (int c = 0; c < ncol; c++) {
            csv_number(f, col[c][r * (stride && stride[c] > 0 ? stride[c] : 1)]);
            fputc(c + 1 < ncol ? ',' : '\n', f);
        }
        if (ncol == 0)
            fputc('\n', f);
    }
    return gf_output_fclose(&out, f, err);
}
