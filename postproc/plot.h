/* Figures through gnuplot (../shared/DESIGN.md: gnuplot-nox, driven from postproc/). This is
 * the edge: the data and a script go to a private temporary folder, gnuplot runs as a child
 * process (posix_spawnp, no shell), and the figure is written to a temporary name beside the
 * target and renamed on success, so a failed plot leaves nothing behind. The plot content
 * (which series, labels) is plain data built by the caller.
 *
 * Legends sit below each panel's plot area (gnuplot's `key outside below`), never on the
 * data; a panel with a note (e.g. "negligible") prints it in the middle of its frame over a
 * fixed y range, so that a curve that is zero to round-off is not autoscaled into noise.
 * Tables: gf_plot_write_csv writes the numbers of a figure beside it, atomically as well. */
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
    int marks;        /* 1: points only, no line (e.g. A(0) at w = 0); overrides points */
    int dashed;       /* 1: dashed line (limits, Richardson extrapolation) */
    int color;        /* gnuplot line colour index (1..); 0: the series' position in the panel */
    const double *y2; /* [n] upper edge of a band filled between y and y2 (borrowed), or NULL */
    long y2stride;    /* step between consecutive y2 values; <= 0: 1 */
} gf_plot_series;

typedef struct gf_plot_panel {
    char title[160];  /* panel title */
    char xlabel[96];  /* x axis label with unit */
    char ylabel[96];  /* y axis label with unit */
    int logy;         /* 1: logarithmic y axis */
    int xzero;        /* 1: the x axis starts at 0 (panel sizes, frequencies with their w = 0 limit) */
    char note[200];   /* text in the middle of the frame ("" for none), e.g. "negligible: ..." */
    int yfixed;       /* 1: y range [ymin, ymax] instead of autoscaling */
    double ymin, ymax;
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

/* Palettes of a map: diverging about 0 over [-zlim, zlim] (blue, white, red), sequential over
 * [0, zlim] (viridis, for amplitudes), cyclic over [-zlim, zlim] (the ends the same colour, for
 * phases in deg with zlim = 180). */
enum { GF_PLOT_PALETTE_DIVERGING = 0, GF_PLOT_PALETTE_SEQUENTIAL = 1, GF_PLOT_PALETTE_CYCLIC = 2 };

/* A colour map of z[ny][nx] on the uniform grid x[nx], y[ny] (gnuplot `with image`, equal axis
 * scales, over the palette's range, zlim <= 0: max |z|) with nseg line segments
 * seg[nseg][4] = (x0, y0, x1, y1) drawn over it (e.g. the hull's waterline). NaN values are not
 * drawn: the grey behind the map shows through. */
typedef struct gf_plot_map {
    char title[200], xlabel[96], ylabel[96], cblabel[96];
    int nx, ny;
    const double *x, *y, *z; /* borrowed */
    double zlim;
    int palette;             /* GF_PLOT_PALETTE_* */
    long nseg;
    const double *seg;       /* borrowed */
    int width, height;       /* <= 0: 1000 x 600 (gf_plot_write_maps: of each map) */
} gf_plot_map;
int gf_plot_write_map(const gf_plot_map *m, const char *path, const char *format, gf_error *err);
/* n maps (1..GF_PLOT_PANEL_MAX) stacked top to bottom in one figure under title ("" for none);
 * the size is the first map's width and n times its height. */
int gf_plot_write_maps(const gf_plot_map *m, int n, const char *title, const char *path, const char *format,
                       gf_error *err);

/* A CSV table: ncol named columns of nrow numbers, column c's value in row r at
 * col[c][r * stride[c]] (stride NULL: all 1), written with %.17g (so that it reads back to the
 * same doubles); NaN as "nan", infinities as "inf"/"-inf". With text != NULL a first column
 * named text_name holds text[r] (quoted when it holds a comma or a quote). Written to a
 * temporary name and renamed, like the figures. */
int gf_plot_write_csv(const char *path, int ncol, const char *const *names, long nrow, const double *const *col,
                      const long *stride, const char *text_name, const char *const *text, gf_error *err);

#endif
