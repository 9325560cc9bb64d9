/* The library's panel-influence kernel for the BEM: the free-surface Green function
 * (solver/green.h) integrated over flat panels (solver/panel_integrals.h). Those two
 * modules belong to other areas; until they are in the tree this build has no kernel
 * and gf_bem_solve reports GF_EUNSUPPORTED unless the caller supplies one. */
#include "solver/bem.h"

const gf_bem_kernel *gf_bem_default_kernel(void) { return NULL; }
