#include "solver/base/status.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

int gf_error_set(gf_error *err, int code, const char *file, int line, const char *function,
                 const char *format, ...)
{
    if (err == NULL || err->code != GF_OK)
        return code;
    err->code = code;
    err->file = file;
    err->line = line;
    err->function = function;
    va_list ap;
    va_start(ap, format);
    vsnprintf(err->message, sizeof err->message, format, ap);
    va_end(ap);
    return code;
}

void gf_error_prefix(gf_error *err, const char *format, ...)
{
    if (err == NULL || err->code == GF_OK)
        return;
    char head[GF_ERROR_MESSAGE_MAX];
    va_list ap;
    va_start(ap, format);
    int n = vsnprintf(head, sizeof head, format, ap);
    va_end(ap);
    if (n < 0)
        return;
    char joined[GF_ERROR_MESSAGE_MAX];
    snprintf(joined, sizeof joined, "%s: %s", head, err->message);
    memcpy(err->message, joined, sizeof joined);
}

void gf_error_clear(gf_error *err)
{
    if (err == NULL)
        return;
    memset(err, 0, sizeof *err);
}

const char *gf_status_name(int code)
{
    switch (code) {
    case GF_OK: return "ok";
    case GF_EINVAL: return "invalid input";
    case GF_EPARSE: return "parse error";
    case GF_EIO: return "I/O error";
    case GF_ENOMEM: return "out of memory";
    case GF_ENUMERIC: return "numerical failure";
    case GF_EUNSUPPORTED: return "unsupported";
    case GF_ELIB: return "library failure";
    case GF_EINTERNAL: return "internal error";
    default: return "unknown error";
    }
}

int gf_status_exit_code(int code)
{
    switch (code) {
    case GF_OK: return 0;
    case GF_EINVAL:
    case GF_EPARSE: return 1;
    case GF_EIO: return 3;
    case GF_ENUMERIC: return 4;
    case GF_ENOMEM: return 5;
    case GF_EUNSUPPORTED: return 6;
    case GF_ELIB: return 7;
    default: return 70;
    }
}

void *gf_malloc(size_t n, size_t size, gf_error *err)
{
    if (n == 0 || size == 0)
        n = size = 1;
    if (n > SIZE_MAX / size) {
        GF_ERROR(err, GF_ENOMEM, "allocation of %zu x %zu bytes overflows", n, size);
        return NULL;
    }
    void *p = malloc(n * size);
    if (p == NULL)
        GF_ERROR(err, GF_ENOMEM, "cannot allocate %.1f MiB", (double)n * (double)size / 1048576.0);
    return p;
}

void *gf_calloc(size_t n, size_t size, gf_error *err)
{
    if (n == 0 || size == 0)
        n = size = 1;
    void *p = calloc(n, size);
    if (p == NULL)
        GF_ERROR(err, GF_ENOMEM, "cannot allocate %.1f MiB", (double)n * (double)size / 1048576.0);
    return p;
}

void *gf_alloc_huge_pages(size_t n, size_t size)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const size_t huge = (size_t)2 << 20;
    if (size == 0 || n > SIZE_MAX / size || n * size < huge || n * size > SIZE_MAX - huge)
        return NULL;
    const size_t rounded = (n * size + huge - 1) / huge * huge;
    void *p = NULL;
    if (posix_memalign(&p, huge, rounded) != 0)
        return NULL;
    (void)madvise(p, rounded, MADV_HUGEPAGE); /* advice only: refused, the pages stay small */
    return p;
#else
    (void)n;
    (void)size;
    return NULL;
#endif
}

void gf_prefault_pages(void *p, size_t bytes)
{
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
    if (p != NULL && bytes > 0) /* refused (EINVAL: older kernel, p not page-aligned): faults as before */
        (void)madvise(p, bytes, MADV_POPULATE_WRITE);
#else
    (void)p;
    (void)bytes;
#endif
}

void gf_free_ptr(void *pp)
{
    void **p = (void **)pp;
    if (p == NULL)
        return;
    free(*p);
    *p = NULL;
}
