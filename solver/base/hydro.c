#include "solver/base/hydro.h"

#include <math.h>
#include <stdlib.h>

gf_hydro *gf_hydro_alloc(int nfreq, int nheading, gf_error *err)
{
    if (nfreq < 0 || nheading < 0) {
        GF_ERROR(err, GF_EINVAL, "need nfreq >= 0 and nheading >= 0 (got %d, %d)", nfreq, nheading);
        return NULL;
    }
    gf_hydro *h = gf_calloc(1, sizeof *h, err);
    if (h == NULL)
        return NULL;
    h->nfreq = nfreq;
    h->nheading = nheading;
    h->rho = 1025.0;
    h->g = 9.81;
    h->depth = INFINITY;
    size_t nf = (size_t)nfreq, nx = (size_t)nfreq * (size_t)nheading * 6;
    h->omega = gf_calloc(nf, sizeof(double), err);
    h->heading = gf_calloc((size_t)nheading, sizeof(double), err);
    h->added_mass = gf_calloc(nf * 36, sizeof(double), err);
    h->damping = gf_calloc(nf * 36, sizeof(double), err);
    h->excitation = gf_calloc(nx, sizeof(double complex), err);
    h->froude_krylov = gf_calloc(nx, sizeof(double complex), err);
    h->scattering = gf_calloc(nx, sizeof(double complex), err);
    if (!h->omega || !h->heading || !h->added_mass || !h->damping || !h->excitation || !h->froude_krylov ||
        !h->scattering) {
        gf_hydro_free(&h);
        return NULL;
    }
    return h;
}

void gf_hydro_free(gf_hydro **hydro)
{
    if (hydro == NULL || *hydro == NULL)
        return;
    gf_hydro *h = *hydro;
    free(h->omega);
    free(h->heading);
    free(h->added_mass);
    free(h->damping);
    free(h->excitation);
    free(h->froude_krylov);
    free(h->scattering);
    free(h->rao);
    free(h);
    *hydro = NULL;
}
