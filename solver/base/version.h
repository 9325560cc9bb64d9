/* The program's version and the source revision it was built from, recorded in every
 * output file. Both live in solver/version.c, the one object the Makefile rebuilds when the
 * revision changes (a revision compiled into every object would go stale: make does not
 * rebuild objects when a -D value changes). */
#ifndef GF_VERSION_INFO_H
#define GF_VERSION_INFO_H

/* "0.3.1" */
const char *gf_version(void);
/* `git describe --always --dirty` of the source tree at build time ("3360f1e",
 * "3360f1e-dirty" for uncommitted changes), or "unknown" outside git. */
const char *gf_source_revision(void);

#endif
