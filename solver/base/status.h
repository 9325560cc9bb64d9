/* One error-reporting path for all of gyroflume (after SUNDIALS' cvode error handler).
 *
 * Library functions return an int status: GF_OK (0) or one of the gf_status codes,
 * and fill a caller-owned gf_error with the message and the place it was raised.
 * Library code never prints, exits or aborts; the command-line program at the edge
 * turns a gf_error into one line on stderr and an exit code (gf_status_exit_code). */
#ifndef GF_STATUS_H
#define GF_STATUS_H

#include <stddef.h>

typedef enum gf_status {
    GF_OK = 0,
    GF_EINVAL = 1,       /* bad input: a value out of range, an inconsistent option */
    GF_EPARSE = 2,       /* a file that does not follow its format */
    GF_EIO = 3,          /* a file that cannot be opened, read or written */
    GF_ENOMEM = 4,       /* allocation failed, or a planned problem will not fit in memory */
    GF_ENUMERIC = 5,     /* a numerical failure: singular matrix, no convergence, NaN */
    GF_EUNSUPPORTED = 6, /* a valid request this build cannot do */
    GF_ELIB = 7,         /* an external library (HDF5, Gmsh, UMFPACK, LAPACK) failed */
    GF_EINTERNAL = 8     /* a broken invariant: a bug in gyroflume */
} gf_status;

#define GF_ERROR_MESSAGE_MAX 1024

typedef struct gf_error {
    int code;                           /* gf_status of the first error raised, GF_OK if none */
    char message[GF_ERROR_MESSAGE_MAX]; /* what is wrong, with file/line/panel and what was expected */
    const char *file;                   /* source file of gyroflume that raised it */
    int line;                           /* its line */
    const char *function;               /* its function */
} gf_error;

/* Record an error (the first one wins, later ones are ignored so the root cause survives)
 * and return code, so that callers write `return GF_ERROR(err, GF_EINVAL, "...", ...)`.
 * err may be NULL. */
int gf_error_set(gf_error *err, int code, const char *file, int line, const char *function,
                 const char *format, ...) __attribute__((format(printf, 6, 7)));
#define GF_ERROR(err, code, ...) gf_error_set((err), (code), __FILE__, __LINE__, __func__, __VA_ARGS__)

/* Prefix an existing message with context ("reading case tug.cfg: ..."). */
void gf_error_prefix(gf_error *err, const char *format, ...) __attribute__((format(printf, 2, 3)));

void gf_error_clear(gf_error *err);
const char *gf_status_name(int code);

/* Documented process exit codes (README "Exit codes"):
 * 0 success, 1 bad input (EINVAL, EPARSE), 2 usage error (set by the CLI itself),
 * 3 I/O, 4 numerical failure, 5 out of memory, 6 unsupported, 7 library failure, 70 internal. */
int gf_status_exit_code(int code);
#define GF_EXIT_USAGE 2

/* Allocation helpers that record GF_ENOMEM with the size asked for. */
void *gf_malloc(size_t n, size_t size, gf_error *err);
void *gf_calloc(size_t n, size_t size, gf_error *err);
/* Memory for a big array (bytes >= 2 MiB, one huge page), aligned to 2 MiB, rounded up to whole
 * 2 MiB pages and advised for transparent huge pages (Linux madvise), so that first-touch faults
 * of 4 KiB pages and TLB misses fall (the Green-function tables, the influence matrices, the
 * recorded series). Contents undefined; free() releases it. Returns NULL, recording nothing,
 * where it does not apply (smaller arrays, no madvise, allocation refused): the caller then
 * takes gf_malloc or gf_calloc. */
void *gf_alloc_huge_pages(size_t n, size_t size);
/* Prefault the pages of [p, p + bytes) for writing in one call (Linux >= 5.14
 * madvise(MADV_POPULATE_WRITE)), so that the array's first writes take no page faults: one
 * call replaces a fault per page, which on virtual machines costs far more than the kernel's
 * own work. Advice only: nothing happens where it does not apply (other systems, older
 * kernels, p not page-aligned, e.g. a small calloc). */
void gf_prefault_pages(void *p, size_t bytes);
/* free(*p) and set *p = NULL (CHOLMOD style). */
void gf_free_ptr(void *pp);

#endif
