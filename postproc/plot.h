/* Figures through gnuplot (../shared/DESIGN.md: gnuplot-nox, driven from postproc/). This is
 * the edge: the data and a script go to a private temporary folder, gnuplot runs as a child
 * process (posix_spawnp, no shell), and the figure is written to a temporary name beside the
 * target and renamed on success, so a failed plot leaves nothing behind. The plot content
 * (which series, labels) is plain data built by the caller. */
#ifndef GF_PLOT_H
#define GF_PLOT_H

#include "solver/base/status.h"

#define GF_PLOT_SERIES_MAX 12
#define GF_PLOT_PANEL_MAX 6

typedef struct gf_plot_series {
    char title[128];  /* legend entry ("" for none) */
    long n;           /* number of points */
    const double *x;  /* [n] abscissae (borrowed) */
    const double *y;  /* [n] ordinates (borrowed) */
    long xstride;     /* step between consecutive x values in the array; <= 0: 1 */
    long ystride;     /* step between consecutive y values in the array; <= 0: 1 */
    int points;       /* 1: points with lines (sweeps), 0: lines (time series) */
} gf_plot_series;

typedef struct gf_plot_panel {
    char title[160];  /* panel title */
    char xlabel[96];  /* x axis label with unit */
    char ylabel[96];  /* y axis label with unit */
    int logy;         /* 1: logarithmic y axis */
    int nseries;      /* number of series */
    gf_plot_series series[GF_PLOT_SERIES_MAX];
} gf_plot_panel;

typedef struct gf_plot_figure {
    char title[200];  /* figure title (multiplot) */
    int rows, cols;   /* panel layout; rows * cols >= npanel */
    int npanel;       /* number of panels */
    int width, height;/* pixels (png) or points (svg); <= 0: 1000 x 320 per row */
    gf_plot_panel panel[GF_PLOT_PANEL_MAX];
} gf_plot_figure;

/* 1 if a gnuplot executable is on PATH. */
int gf_plot_available(void);
/* Write fig to path as png (pngcairo) or svg. */
int gf_plot_write(const gf_plot_figure *fig, const char *path, const char *format, gf_error *err);

#endif
