#include "solver/base/version.h"

#ifndef GF_VERSION
#define GF_VERSION "unknown"
#endif
#ifndef GF_GIT_REV
#define GF_GIT_REV "unknown"
#endif

const char *gf_version(void)
{
    return GF_VERSION;
}

const char *gf_source_revision(void)
{
    return GF_GIT_REV;
}
