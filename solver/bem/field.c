/* Frequency-domain wave fields at points from the stored panel solution (solver/bem/field.h). */
#include "solver/bem/field.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/dispersion.h"
#include "solver/bem/bem.h"
#include "solver/bem/field_expansion.h"
#include "solver/bem/linear_solver.h"
#include "solver/green/green.h"
#include "solver/panel/panel_integrals.h"

/* Relative step of the velocity's central differences (of the distance to the nearest panel and
 * of the wavelength over 2 pi): truncation error about step^2 / 6 (2e-5), and a change of the
 * Rankine far-field rule (1e-7, below) between the two points costs about 1e-7 / step (1e-5). */
#define FIELD_DIFF_STEP 1e-2

struct gf_field {
    gf_field_input in;
    gf_field_options opt;
    int npanel, nwetted, nfreq, nheading;
    gf_panel *panel;      /* [npanel] */
    gf_panel_brief *brief; /* [npanel] what the wave part's row evaluation needs */
    gf_panel *image_fs;   /* [npanel] the panels reflected in z = 0 (the free-surface image term) */
    gf_panel *image_bed;  /* [npanel] reflected in z = -h (the bed image), or NULL in deep water */
    gf_panel_rankine_rule rule; /* far-field rules of the Rankine integrals */
    unsigned char *lid;   /* [npanel] 1 for lid panels */
    double (*gnormal)[6]; /* [npanel] generalised normals n_j (0 on lid panels) */
    double *seg;          /* [nseg][4] the waterline (x0, y0, x1, y1) */
    int nseg;
    double box[6];        /* bounding box of the wetted panels: min x, y, z, max x, y, z (m) */
    double rmax;          /* largest panel radius (m) */
};

void gf_field_options_init(gf_field_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->tol = 1e-6;
    opt->expansion = 1;
    opt->expansion_radius = 1.25;
}

void gf_field_expansion_region(const gf_field *field, double centre[2], double *radius)
{
    double Rb;
    gf_field_expansion_circle(field->panel, field->npanel, centre, &Rb);
    *radius = field->opt.expansion && isfinite(field->in.hydro->depth) ? field->opt.expansion_radius * Rb : INFINITY;
}

void gf_incident_wave(double omega, double k, double depth, double g, double heading_deg, const double x[3],
                      double complex *phi, double complex dphi[3])
{
    double b = heading_deg * M_PI / 180, cb = cos(b), sb = sin(b);
    double complex e = cexp(-I * k * (x[0] * cb + x[1] * sb));
    double vz, dz; /* cosh k(z+h)/cosh kh and its z-derivative, overflow-free */
    if (isinf(depth) || k * depth > 350) {
        vz = exp(k * x[2]);
        dz = k * vz;
    } else {
        double h = depth, z = x[2];
        vz = exp(k * z) * (1 + exp(-2 * k * (z + h))) / (1 + exp(-2 * k * h));
        dz = k * exp(k * z) * (1 - exp(-2 * k * (z + h))) / (1 + exp(-2 * k * h));
    }
    double complex a = I * g / omega * e;
    *phi = a * vz;
    dphi[0] = -I * k * cb * a * vz;
    dphi[1] = -I * k * sb * a * vz;
    dphi[2] = a * dz;
}

int gf_field_nfreq(const gf_field *field) { return field->nfreq; }
int gf_field_nheading(const gf_field *field) { return field->nheading; }

void gf_field_free(gf_field **field)
{
    if (!field || !*field)
        return;
    gf_field *f = *field;
    free(f->panel);
    free(f->brief);
    free(f->image_fs);
    free(f->image_bed);
    free(f->lid);
    free(f->gnormal);
    free(f->seg);
    free(f);
    *field = NULL;
}

static int check_input(const gf_field_input *in, gf_error *err)
{
    if (!in || !in->mesh || !in->hydro)
        return GF_ERROR(err, GF_EINVAL, "field: need the mesh and the hydrodynamic table of the solution");
    if (!in->radiation_potential || !in->diffraction_potential)
        return GF_ERROR(err, GF_EINVAL,
                        "field: the solution holds no per-panel %s potentials (solve with bem.keep_solution = true)",
                        !in->radiation_potential ? "radiation" : "diffraction");
    const gf_mesh *m = in->mesh;
    const gf_hydro *h = in->hydro;
    if (m->symmetry != GF_SYM_NONE)
        return GF_ERROR(err, GF_EINVAL, "field: mesh '%s' stores a symmetric part (%s); the field needs the whole body",
                        m->name, gf_symmetry_name(m->symmetry));
    if (!(h->depth > 0) || !(h->g > 0) || !(h->rho > 0))
        return GF_ERROR(err, GF_EINVAL, "field: depth %g, g %g, rho %g: each must be > 0", h->depth, h->g, h->rho);
    for (int f = 0; f < h->nfreq; f++)
        if (!(h->omega[f] > 0) || !isfinite(h->omega[f]))
            return GF_ERROR(err, GF_EINVAL, "field: frequency %d is %g rad/s; expected finite and > 0", f + 1,
                            h->omega[f]);
    for (int p = 0; p < m->npanel; p++)
        for (int v = 0; v < gf_mesh_panel_nvertex(m, p); v++) {
            double z = m->vertex[3 * m->panel[4 * p + v] + 2];
            if (z > 1e-9 * (1 + fabs(h->depth < INFINITY ? h->depth : 1)))
                return GF_ERROR(err, GF_EINVAL, "field: panel %d of mesh '%s' has a vertex above z = 0 (z = %g m)", p + 1,
                                m->name, z);
            if (z < -h->depth)
                return GF_ERROR(err, GF_EINVAL, "field: panel %d of mesh '%s' lies below the bed (z = %g m, depth %g m)",
                                p + 1, m->name, z, h->depth);
        }
    return GF_OK;
}

int gf_field_alloc(const gf_field_input *in, const gf_field_options *opt, gf_field **out, gf_error *err)
{
    *out = NULL;
    int rc = check_input(in, err);
    if (rc)
        return rc;
    gf_field *f = gf_calloc(1, sizeof *f, err);
    if (!f)
        return err->code;
    f->in = *in;
    if (opt)
        f->opt = *opt;
    else
        gf_field_options_init(&f->opt);
    if (!(f->opt.tol > 0))
        f->opt.tol = 1e-6;
    if (!(f->opt.expansion_tol > 0))
        f->opt.expansion_tol = f->opt.tol;
    if (f->opt.expansion_radius == 0)
        f->opt.expansion_radius = 1.25;
    if (!(f->opt.expansion_radius > 1) || !isfinite(f->opt.expansion_radius)) {
        double r = f->opt.expansion_radius;
        free(f);
        return GF_ERROR(err, GF_EINVAL, "field: expansion radius %g R_b; expected a finite factor > 1", r);
    }
    const gf_mesh *m = in->mesh;
    f->npanel = m->npanel;
    f->nfreq = in->hydro->nfreq;
    f->nheading = in->hydro->nheading;
    f->panel = gf_malloc((size_t)m->npanel, sizeof *f->panel, err);
    f->lid = f->panel ? gf_calloc((size_t)m->npanel, 1, err) : NULL;
    f->gnormal = f->lid ? gf_malloc((size_t)m->npanel, sizeof *f->gnormal, err) : NULL;
    f->brief = f->gnormal ? gf_malloc((size_t)m->npanel, sizeof *f->brief, err) : NULL;
    f->image_fs = f->brief ? gf_malloc((size_t)m->npanel, sizeof *f->image_fs, err) : NULL;
    int finite = isfinite(in->hydro->depth);
    f->image_bed = f->image_fs && finite ? gf_malloc((size_t)m->npanel, sizeof *f->image_bed, err) : NULL;
    if (!f->image_fs || (finite && !f->image_bed)) {
        gf_field_free(&f);
        return err->code;
    }
    for (int i = 0; i < 3; i++) {
        f->box[i] = INFINITY;
        f->box[3 + i] = -INFINITY;
    }
    const double *ref = in->hydro->ref;
    for (int p = 0; p < m->npanel; p++) {
        if ((rc = gf_panel_from_mesh(&f->panel[p], m, p, err))) {
            gf_error_prefix(err, "field");
            gf_field_free(&f);
            return rc;
        }
        const gf_panel *P = &f->panel[p];
        gf_panel_brief_init(P, &f->brief[p]);
        gf_panel_reflect(P, -1, 0, &f->image_fs[p]);
        if (finite)
            gf_panel_reflect(P, -1, -2 * in->hydro->depth, &f->image_bed[p]);
        f->lid[p] = m->part[p] == GF_PART_LID;
        f->rmax = fmax(f->rmax, P->radius);
        if (f->lid[p]) {
            memset(f->gnormal[p], 0, sizeof f->gnormal[p]);
            continue;
        }
        f->nwetted++;
        const double *n = P->normal, *c = P->centroid;
        double r[3] = {c[0] - ref[0], c[1] - ref[1], c[2] - ref[2]};
        double g[6] = {n[0], n[1], n[2], r[1] * n[2] - r[2] * n[1], r[2] * n[0] - r[0] * n[2], r[0] * n[1] - r[1] * n[0]};
        memcpy(f->gnormal[p], g, sizeof g);
        for (int v = 0; v < P->nvertex; v++)
            for (int i = 0; i < 3; i++) {
                f->box[i] = fmin(f->box[i], P->vertex[v][i]);
                f->box[3 + i] = fmax(f->box[3 + i], P->vertex[v][i]);
            }
    }
    if (f->nwetted == 0) {
        gf_field_free(&f);
        return GF_ERROR(err, GF_EINVAL, "field: mesh '%s' has no wetted panels", m->name);
    }
    if (in->hydro->depth < INFINITY && -f->box[2] > in->hydro->depth) {
        double d = -f->box[2];
        gf_field_free(&f);
        return GF_ERROR(err, GF_EINVAL, "field: the body reaches z = %g m, below the bed at depth %g m", -d,
                        in->hydro->depth);
    }
    if ((rc = gf_bem_waterline(m, &f->seg, &f->nseg, err))) {
        gf_error_prefix(err, "field: the waterline of mesh '%s'", m->name);
        gf_field_free(&f);
        return rc;
    }
    /* Rankine integrals to an estimated 1e-7 relative, the BEM's far-field rules
     * (solver/bem/bem_kernel.c) */
    gf_panel_rankine_rule_init(&f->rule, 1e-7);
    *out = f;
    return GF_OK;
}

/* ---- point classes ---------------------------------------------------------------------------- */

/* Distance from x to the flat polygon P (m). */
static double panel_distance(const gf_panel *P, const double x[3])
{
    double d[3] = {x[0] - P->centroid[0], x[1] - P->centroid[1], x[2] - P->centroid[2]};
    double h = d[0] * P->normal[0] + d[1] * P->normal[1] + d[2] * P->normal[2];
    double u = d[0] * P->e1[0] + d[1] * P->e1[1] + d[2] * P->e1[2];
    double v = d[0] * P->e2[0] + d[1] * P->e2[1] + d[2] * P->e2[2];
    /* inside the (convex or star-shaped about c) polygon: left of every counter-clockwise edge */
    int inside = 1;
    double best = INFINITY;
    for (int i = 0; i < P->nvertex; i++) {
        const double *a = P->local[i], *b = P->local[(i + 1) % P->nvertex];
        double ex = b[0] - a[0], ey = b[1] - a[1], L2 = ex * ex + ey * ey;
        if (ex * (v - a[1]) - ey * (u - a[0]) < 0)
            inside = 0;
        double t = L2 > 0 ? fmin(1, fmax(0, ((u - a[0]) * ex + (v - a[1]) * ey) / L2)) : 0;
        double px = a[0] + t * ex - u, py = a[1] + t * ey - v;
        best = fmin(best, px * px + py * py);
    }
    return inside ? fabs(h) : sqrt(best + h * h);
}

/* Even-odd crossing test of (x, y) against the waterline segments. */
static int inside_waterline(const gf_field *f, double x, double y)
{
    int c = 0;
    for (int s = 0; s < f->nseg; s++) {
        const double *q = f->seg + 4 * s;
        if ((q[1] > y) != (q[3] > y)) {
            double xc = q[0] + (y - q[1]) * (q[2] - q[0]) / (q[3] - q[1]);
            if (xc > x)
                c ^= 1;
        }
    }
    return c;
}

/* Solid angle of the wetted surface and its mirror image in z = 0 seen from x: -4 pi inside the
 * closed doubled body, 0 outside (gf_panel_rankine sign convention, outward normals). */
static double doubled_solid_angle(const gf_field *f, const double x[3])
{
    double omega = 0;
    for (int p = 0; p < f->npanel; p++) {
        if (f->lid[p])
            continue;
        gf_panel_rankine r, ri;
        gf_panel_rankine_eval(&f->panel[p], x, GF_PANEL_NEED_D, 1, &r);
        gf_panel_rankine_image(&f->panel[p], -1, 0, x, GF_PANEL_NEED_D, 1, &ri);
        omega += r.D + ri.D; /* the reflected panel with the reflected normal: outward on the mirror body */
    }
    return omega;
}

static int classify_one(const gf_field *f, const double x[3])
{
    const double *b = f->box;
    double pad = 2 * f->rmax;
    int near = x[0] >= b[0] - pad && x[0] <= b[3] + pad && x[1] >= b[1] - pad && x[1] <= b[4] + pad &&
               x[2] >= b[2] - pad;
    if (!near)
        return GF_FIELD_WATER;
    for (int p = 0; p < f->npanel; p++)
        if (!f->lid[p] && panel_distance(&f->panel[p], x) <= GF_FIELD_SURFACE_GAP * f->panel[p].radius)
            return GF_FIELD_SURFACE;
    if (x[2] >= 0)
        return inside_waterline(f, x[0], x[1]) ? GF_FIELD_UNDER : GF_FIELD_WATER;
    if (x[0] < b[0] || x[0] > b[3] || x[1] < b[1] || x[1] > b[4] || x[2] < b[2])
        return GF_FIELD_WATER;
    return doubled_solid_angle(f, x) < -2 * M_PI ? GF_FIELD_INSIDE : GF_FIELD_WATER;
}

int gf_field_classify(const gf_field *field, long n, const double (*xyz)[3], unsigned char *cls, gf_error *err)
{
    double h = field->in.hydro->depth, tiny = 1e-9 * (h < INFINITY ? h : 1);
    for (long i = 0; i < n; i++) {
        const double *x = xyz[i];
        if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
            return GF_ERROR(err, GF_EINVAL, "field: point %ld (%g, %g, %g) is not finite", i + 1, x[0], x[1], x[2]);
        if (x[2] > tiny)
            return GF_ERROR(err, GF_EINVAL, "field: point %ld (%g, %g, %g) is above the free surface z = 0", i + 1,
                            x[0], x[1], x[2]);
        if (x[2] < -h - tiny)
            return GF_ERROR(err, GF_EINVAL, "field: point %ld (%g, %g, %g) is below the bed (depth %g m)", i + 1, x[0],
                            x[1], x[2], h);
    }
    int nt = field->opt.threads > 0 ? field->opt.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 64) num_threads(nt)
    for (long i = 0; i < n; i++) {
        double x[3] = {xyz[i][0], xyz[i][1], fmin(0, fmax(-h, xyz[i][2]))};
        cls[i] = (unsigned char)classify_one(field, x);
    }
    return GF_OK;
}

/* ---- potentials at points --------------------------------------------------------------------- */

typedef struct freq_setup {
    const gf_field *f;
    gf_panel_green pg;
    double omega, K, k;
    int nr;                /* 6 + nheading right-hand sides */
    double complex *dip;   /* [npanel][nr] dipole strength: phi on wetted panels, 0 on the lid */
    double complex *src;   /* [npanel][nr] source strength: -v_n on wetted panels, -mu on the lid */
    double coef_self, coef_fs, coef_bed; /* coefficients of the Rankine terms 1/r, 1/r1, 1/r2 of the set-up */
} freq_setup;

/* The Rankine terms of the set-up as coefficients of the panel, its free-surface image and its bed
 * image (solver/green/green.h: 1/r, +-1/r1, 1/r2). */
static int rankine_terms(freq_setup *F, gf_error *err)
{
    const gf_panel_green *pg = &F->pg;
    double depth = F->f->in.hydro->depth;
    F->coef_self = F->coef_fs = F->coef_bed = 0;
    for (int k = 0; k < pg->nterm; k++) {
        if (pg->zsign[k] > 0 && pg->zshift[k] == 0)
            F->coef_self += pg->coef[k];
        else if (pg->zsign[k] < 0 && pg->zshift[k] == 0)
            F->coef_fs += pg->coef[k];
        else if (pg->zsign[k] < 0 && isfinite(depth) && fabs(pg->zshift[k] + 2 * depth) <= 1e-12 * depth)
            F->coef_bed += pg->coef[k];
        else
            return GF_ERROR(err, GF_EUNSUPPORTED, "field: unexpected Rankine term (zsign %g, zshift %g)", pg->zsign[k],
                            pg->zshift[k]);
    }
    return GF_OK;
}

/* 4 pi phi(x) = sum_j dip_j D_j(x) + src_j S_j(x) for every right-hand side, the wave part of S
 * and D by the row evaluation of the BEM's assembly (gf_panel_influence_wave_row: the numbers of
 * gf_panel_influence_wave) and the Rankine terms on the panel and its images; *dmin (may be
 * NULL) gets the smallest distance from x to a panel's bounding sphere (m, >= 0). work: 2 npanel. */
static int potential_at(const freq_setup *F, const double x[3], double complex *phi, double *dmin,
                        double complex *work, gf_error *err)
{
    const gf_field *f = F->f;
    int nr = F->nr, np = f->npanel;
    double complex *Sw = work, *Dw = work + np;
    int rc = gf_panel_influence_wave_row(&F->pg, f->panel, f->brief, np, NULL, x, Sw, Dw, NULL, err);
    if (rc) {
        gf_error_prefix(err, "field: at the point (%g, %g, %g)", x[0], x[1], x[2]);
        return rc;
    }
    for (int r = 0; r < nr; r++)
        phi[r] = 0;
    double dm = INFINITY;
    for (int p = 0; p < np; p++) {
        const gf_panel *P = &f->panel[p];
        int need = f->lid[p] ? GF_PANEL_NEED_S : GF_PANEL_NEED_S | GF_PANEL_NEED_D;
        gf_panel_rankine r0, r1, r2 = {0};
        gf_panel_rankine_eval_rule(P, x, need, 1, &f->rule, &r0);
        gf_panel_rankine_eval_rule(&f->image_fs[p], x, need, 1, &f->rule, &r1);
        if (F->coef_bed != 0)
            gf_panel_rankine_eval_rule(&f->image_bed[p], x, need, 1, &f->rule, &r2);
        double complex S = Sw[p] + F->coef_self * r0.S + F->coef_fs * r1.S + F->coef_bed * r2.S;
        double complex D = Dw[p] + F->coef_self * r0.D + F->coef_fs * r1.D + F->coef_bed * r2.D;
        const double complex *a = F->dip + (size_t)p * nr, *b = F->src + (size_t)p * nr;
        if (f->lid[p])
            for (int r = 0; r < nr; r++)
                phi[r] += b[r] * S;
        else
            for (int r = 0; r < nr; r++)
                phi[r] += a[r] * D + b[r] * S;
        double d = hypot(hypot(x[0] - P->centroid[0], x[1] - P->centroid[1]), x[2] - P->centroid[2]) - P->radius;
        dm = fmin(dm, d);
    }
    for (int r = 0; r < nr; r++)
        phi[r] /= 4 * M_PI;
    if (dmin)
        *dmin = fmax(0, dm);
    return GF_OK;
}

/* phi and grad phi of every right-hand side at x (work: 2 nr + 2 npanel values). */
static int potential_gradient(const freq_setup *F, const double x[3], double complex *phi, double complex (*grad)[3],
                              double complex *work, gf_error *err)
{
    int nr = F->nr;
    double dmin;
    double complex *pw = work + 2 * nr;
    int rc = potential_at(F, x, phi, &dmin, pw, err);
    if (rc || !grad)
        return rc;
    double h = F->f->in.hydro->depth;
    double scale = fmax(dmin, F->f->rmax);
    double step = FIELD_DIFF_STEP * fmin(scale, 1 / F->k);
    double complex *pp = work, *pm = work + nr;
    for (int c = 0; c < 3; c++) {
        double s = step;
        if (c == 2) {
            /* on the free surface and on the bed the representation satisfies the boundary
             * conditions dphi/dz = K phi and dphi/dz = 0 exactly */
            if (-x[2] < 1e-3 * step) {
                for (int r = 0; r < nr; r++)
                    grad[r][2] = F->K * phi[r];
                continue;
            }
            if (x[2] + h < 1e-3 * step) {
                for (int r = 0; r < nr; r++)
                    grad[r][2] = 0;
                continue;
            }
            s = fmin(step, fmin(-x[2], x[2] + h));
        }
        double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
        xp[c] += s;
        xm[c] -= s;
        if ((rc = potential_at(F, xp, pp, NULL, pw, err)) || (rc = potential_at(F, xm, pm, NULL, pw, err)))
            return rc;
        for (int r = 0; r < nr; r++)
            grad[r][c] = (pp[r] - pm[r]) / (2 * s);
    }
    return GF_OK;
}

static void setup_free(freq_setup *F)
{
    free(F->dip);
    free(F->src);
    F->dip = F->src = NULL;
}

/* Strengths of frequency ifreq (the Green function is set up by the caller). */
static int setup_strengths(const gf_field *f, int ifreq, freq_setup *F, gf_error *err)
{
    const gf_hydro *h = f->in.hydro;
    int np = f->npanel, nh = f->nheading, nr = 6 + nh;
    F->f = f;
    F->nr = nr;
    F->omega = h->omega[ifreq];
    F->K = F->omega * F->omega / h->g;
    F->k = gf_wavenumber(F->omega, h->depth, h->g);
    F->dip = gf_malloc((size_t)np * (size_t)nr, sizeof *F->dip, err);
    F->src = F->dip ? gf_malloc((size_t)np * (size_t)nr, sizeof *F->src, err) : NULL;
    if (!F->src) {
        setup_free(F);
        return err->code;
    }
    const double complex *rad = f->in.radiation_potential + (size_t)ifreq * 6 * np;
    const double complex *dif = f->in.diffraction_potential + (size_t)ifreq * nh * np;
    for (int p = 0; p < np; p++) {
        double complex *a = F->dip + (size_t)p * nr, *b = F->src + (size_t)p * nr;
        const gf_panel *P = &f->panel[p];
        for (int r = 0; r < nr; r++) {
            double complex pot = r < 6 ? rad[(size_t)r * np + p] : dif[(size_t)(r - 6) * np + p];
            if (f->lid[p]) {
                a[r] = 0;
                b[r] = -pot;
                continue;
            }
            double complex vn;
            if (r < 6) {
                vn = f->gnormal[p][r];
            } else {
                double complex ph, dph[3];
                gf_incident_wave(F->omega, F->k, h->depth, h->g, h->heading[r - 6], P->centroid, &ph, dph);
                vn = -(P->normal[0] * dph[0] + P->normal[1] * dph[1] + P->normal[2] * dph[2]);
            }
            a[r] = pot;
            b[r] = -vn;
        }
    }
    return GF_OK;
}

size_t gf_field_work_bytes(const gf_field *field, long n)
{
    (void)n;
    size_t nr = 6 + (size_t)field->nheading;
    int nt = field->opt.threads > 0 ? field->opt.threads : omp_get_max_threads();
    return 2 * (size_t)field->npanel * nr * sizeof(double complex) +
           (size_t)nt * (nr * 8 + 2 * (size_t)field->npanel) * sizeof(double complex);
}

static void put_nan(const gf_field_values *o, long n, long i, int nh)
{
    double complex z = NAN + NAN * I;
    for (int b = 0; b < nh; b++) {
        if (o->incident_elevation)
            o->incident_elevation[(size_t)b * n + i] = z;
        if (o->incident_pressure)
            o->incident_pressure[(size_t)b * n + i] = z;
        if (o->diffraction_elevation)
            o->diffraction_elevation[(size_t)b * n + i] = z;
        if (o->diffraction_pressure)
            o->diffraction_pressure[(size_t)b * n + i] = z;
        for (int c = 0; c < 3; c++) {
            if (o->incident_velocity)
                o->incident_velocity[((size_t)b * n + i) * 3 + c] = z;
            if (o->diffraction_velocity)
                o->diffraction_velocity[((size_t)b * n + i) * 3 + c] = z;
        }
    }
    for (int m = 0; m < 6; m++) {
        if (o->radiation_elevation)
            o->radiation_elevation[(size_t)m * n + i] = z;
        if (o->radiation_pressure)
            o->radiation_pressure[(size_t)m * n + i] = z;
        for (int c = 0; c < 3; c++)
            if (o->radiation_velocity)
                o->radiation_velocity[((size_t)m * n + i) * 3 + c] = z;
    }
}

/* Fill the outputs of point i from phi and grad phi of the right-hand sides. */
static void put_point(const freq_setup *F, const gf_field_values *o, long n, long i, const double x[3],
                      const double complex *phi, const double complex (*grad)[3])
{
    const gf_hydro *h = F->f->in.hydro;
    int nh = F->f->nheading;
    double complex iw = I * F->omega;
    int surface = x[2] >= 0;
    double complex nan = NAN + NAN * I;
    for (int r = 0; r < F->nr; r++) {
        double complex eta = surface ? -iw / h->g * phi[r] : nan, p = -iw * h->rho * phi[r];
        double complex *oe, *op, *ov;
        size_t k;
        if (r < 6) {
            oe = o->radiation_elevation, op = o->radiation_pressure, ov = o->radiation_velocity;
            k = (size_t)r * n + i;
        } else {
            oe = o->diffraction_elevation, op = o->diffraction_pressure, ov = o->diffraction_velocity;
            k = (size_t)(r - 6) * n + i;
        }
        if (oe)
            oe[k] = eta;
        if (op)
            op[k] = p;
        if (ov)
            for (int c = 0; c < 3; c++)
                ov[3 * k + c] = grad[r][c];
    }
    for (int b = 0; b < nh; b++) {
        double complex ph, dph[3];
        gf_incident_wave(F->omega, F->k, h->depth, h->g, h->heading[b], x, &ph, dph);
        size_t k = (size_t)b * n + i;
        if (o->incident_elevation)
            o->incident_elevation[k] = surface ? -iw / h->g * ph : nan;
        if (o->incident_pressure)
            o->incident_pressure[k] = -iw * h->rho * ph;
        if (o->incident_velocity)
            for (int c = 0; c < 3; c++)
                o->incident_velocity[3 * k + c] = dph[c];
    }
}

int gf_field_frequency(const gf_field *field, int ifreq, long n, const double (*xyz)[3], const unsigned char *cls,
                       const gf_field_values *out, gf_error *err)
{
    if (ifreq < 0 || ifreq >= field->nfreq)
        return GF_ERROR(err, GF_EINVAL, "field: frequency index %d is outside 0 .. %d", ifreq, field->nfreq - 1);
    const gf_hydro *h = field->in.hydro;
    freq_setup F = {0};
    int rc = setup_strengths(field, ifreq, &F, err);
    if (rc)
        return rc;
    gf_green *green = gf_green_alloc(h->depth, F.K, err);
    if (!green) {
        setup_free(&F);
        gf_error_prefix(err, "field: the Green function at w = %g rad/s", F.omega);
        return err->code ? err->code : GF_ENUMERIC;
    }
    if ((rc = gf_panel_green_init(&F.pg, green, h->depth, F.K, err))) {
        gf_green_free(&green);
        setup_free(&F);
        return rc;
    }
    F.pg.tol = field->opt.tol;
    if ((rc = rankine_terms(&F, err))) {
        gf_green_free(&green);
        setup_free(&F);
        return rc;
    }
    /* the far points' multipole expansion (finite depth; deep water keeps the panel integrals) */
    gf_field_expansion *fx = NULL;
    int use_expansion = field->opt.expansion && isfinite(h->depth);
    if (use_expansion && field->opt.expansion == GF_FIELD_EXPANSION_AUTO) {
        double c[2], Rb;
        gf_field_expansion_circle(field->panel, field->npanel, c, &Rb);
        const double re = field->opt.expansion_radius * Rb;
        long nfar = 0;
        for (long i = 0; i < n; i++)
            nfar += cls[i] == GF_FIELD_WATER && hypot(xyz[i][0] - c[0], xyz[i][1] - c[1]) >= re;
        long terms = gf_field_expansion_terms(field->panel, field->npanel, h->depth, F.K, F.k,
                                              field->opt.expansion_tol, field->opt.expansion_radius);
        use_expansion = terms >= 0 && nfar > terms;
    }
    if (use_expansion) {
        rc = gf_field_expansion_alloc(field->panel, field->npanel, F.dip, F.src, F.nr, h->depth, F.K, F.k,
                                      field->opt.expansion_tol, field->opt.expansion_radius, field->opt.threads, &fx,
                                      err);
        if (rc == GF_EUNSUPPORTED) {
            fx = NULL;
            *err = (gf_error){0};
        } else if (rc) {
            gf_green_free(&green);
            setup_free(&F);
            gf_error_prefix(err, "field: w = %g rad/s", F.omega);
            return rc;
        }
    }
    size_t fxw = fx ? gf_field_expansion_work(fx) : 0;
    int want_diff = out->diffraction_elevation || out->diffraction_pressure || out->diffraction_velocity ||
                    out->radiation_elevation || out->radiation_pressure || out->radiation_velocity;
    int want_grad = out->diffraction_velocity || out->radiation_velocity;
    int nr = F.nr, nt = field->opt.threads > 0 ? field->opt.threads : omp_get_max_threads();
    double zmin = -h->depth;
    int failed = 0;
    gf_error first = {0};
    long first_i = -1;
#pragma omp parallel num_threads(nt)
    {
        double complex *buf = malloc((size_t)nr * 6 * sizeof *buf);
        double complex *phi = buf, (*grad)[3] = buf ? (double complex(*)[3])(buf + nr) : NULL;
        double complex *work = malloc(((size_t)nr * 2 + 2 * (size_t)field->npanel + fxw) * sizeof *work);
        if (!buf || !work) {
#pragma omp critical(gf_field_error)
            {
                if (first_i < 0) {
                    GF_ERROR(&first, GF_ENOMEM, "field: no memory for the work of a thread");
                    first_i = 0;
                }
#pragma omp atomic write
                failed = 1;
            }
        }
#pragma omp for schedule(dynamic, 8)
        for (long i = 0; i < n; i++) {
            int stop;
#pragma omp atomic read
            stop = failed;
            if (stop || !buf || !work)
                continue;
            if (cls[i] != GF_FIELD_WATER) {
                put_nan(out, n, i, field->nheading);
                continue;
            }
            double x[3] = {xyz[i][0], xyz[i][1], fmin(0, fmax(zmin, xyz[i][2]))};
            gf_error e = {0};
            int r = GF_OK;
            if (want_diff && fx && gf_field_expansion_covers(fx, x))
                gf_field_expansion_eval(fx, x, phi, want_grad ? grad : NULL, work);
            else if (want_diff)
                r = potential_gradient(&F, x, phi, want_grad ? grad : NULL, work, &e);
            else
                for (int q = 0; q < nr; q++)
                    phi[q] = 0, grad[q][0] = grad[q][1] = grad[q][2] = 0;
            if (r) {
#pragma omp critical(gf_field_error)
                {
                    if (first_i < 0 || i < first_i) {
                        first = e;
                        first_i = i;
                    }
#pragma omp atomic write
                    failed = 1;
                }
                continue;
            }
            if (!want_grad)
                for (int q = 0; q < nr; q++)
                    grad[q][0] = grad[q][1] = grad[q][2] = 0;
            put_point(&F, out, n, i, x, phi, (const double complex(*)[3])grad);
        }
        free(buf);
        free(work);
    }
    gf_field_expansion_free(&fx);
    gf_green_free(&green);
    setup_free(&F);
    if (failed) {
        *err = first;
        return first.code ? first.code : GF_EINTERNAL;
    }
    return GF_OK;
}

/* ---- far field -------------------------------------------------------------------------------- */

/* Z(z) normalised by cosh kh (finite depth) and C cosh^2 kh: k^2 / (h (k^2 - K^2) + K), which is
 * C0 cosh^2 k0 h without its overflow; deep water Z = e^{kz}, C = K. */
static void far_factors(const gf_hydro *h, double k, double K, double z, double *Z, double *dZ, double *C)
{
    if (isinf(h->depth) || k * h->depth > 350) {
        *Z = exp(k * z);
        *dZ = k * *Z;
        *C = K;
        return;
    }
    double d = h->depth;
    *Z = exp(k * z) * (1 + exp(-2 * k * (z + d))) / (1 + exp(-2 * k * d));
    *dZ = k * exp(k * z) * (1 - exp(-2 * k * (z + d))) / (1 + exp(-2 * k * d));
    *C = k * k / (d * (k * k - K * K) + K);
}

int gf_field_kochin(const gf_field *field, int ifreq, int ntheta, const double *theta, double complex *kochin,
                    gf_error *err)
{
    if (ifreq < 0 || ifreq >= field->nfreq)
        return GF_ERROR(err, GF_EINVAL, "field: frequency index %d is outside 0 .. %d", ifreq, field->nfreq - 1);
    freq_setup F = {0};
    int rc = setup_strengths(field, ifreq, &F, err);
    if (rc)
        return rc;
    int nr = F.nr;
    for (int t = 0; t < ntheta; t++) {
        double ct = cos(theta[t]), st = sin(theta[t]);
        double complex *H = kochin;
        for (int r = 0; r < nr; r++)
            H[(size_t)r * ntheta + t] = 0;
        for (int p = 0; p < field->npanel; p++) {
            const gf_panel *P = &field->panel[p];
            const double complex *a = F.dip + (size_t)p * nr, *b = F.src + (size_t)p * nr;
            /* the panel integral by its 3 x 3 Gauss rule (the far-field kernel is smooth) */
            double complex S = 0, D = 0;
            for (int q = 0; q < 9; q++) {
                const double *g = P->gauss3[q];
                double Z, dZ, C, k = F.k;
                far_factors(field->in.hydro, k, F.K, g[2], &Z, &dZ, &C);
                double complex e = cexp(I * k * (g[0] * ct + g[1] * st));
                S += g[3] * Z * e;
                D += g[3] * e * (I * k * ct * Z * P->normal[0] + I * k * st * Z * P->normal[1] + dZ * P->normal[2]);
            }
            for (int r = 0; r < nr; r++)
                H[(size_t)r * ntheta + t] += a[r] * D + b[r] * S;
        }
    }
    setup_free(&F);
    return GF_OK;
}

double complex gf_field_far_potential(const gf_field *field, int ifreq, double rho, double z, double complex H)
{
    const gf_hydro *h = field->in.hydro;
    double w = h->omega[ifreq], K = w * w / h->g, k = gf_wavenumber(w, h->depth, h->g);
    double Z, dZ, C;
    far_factors(h, k, K, z, &Z, &dZ, &C);
    return -(I * C / 2) * Z * sqrt(2 / (M_PI * k * rho)) * cexp(-I * (k * rho - M_PI / 4)) * H;
}
