#include "solver/setup/batch.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cases/case.h"
#include "solver/base/json_read.h"

void gf_batch_plan_init(gf_batch_plan *p)
{
    memset(p, 0, sizeof *p);
    p->nmember = 1;
}

void gf_batch_plan_release(gf_batch_plan *p)
{
    for (int k = 0; k < p->nsweep; k++)
        for (int v = 0; v < p->sweep[k].nvalue; v++)
            free(p->sweep[k].value[v]);
    gf_batch_plan_init(p);
}

static char *trim_copy(const char *s, size_t n)
{
    while (n && isspace((unsigned char)*s))
        s++, n--;
    while (n && isspace((unsigned char)s[n - 1]))
        n--;
    char *c = malloc(n + 1);
    if (c) {
        memcpy(c, s, n);
        c[n] = '\0';
    }
    return c;
}

int gf_batch_plan_add(gf_batch_plan *p, const char *spec, gf_error *err)
{
    const char *eq = strchr(spec, '=');
    if (eq == NULL)
        return GF_ERROR(err, GF_EINVAL, "sweep '%s': expected key=v1,v2,...", spec);
    if (p->nsweep >= GF_BATCH_SWEEP_MAX)
        return GF_ERROR(err, GF_EINVAL, "sweep '%s': at most %d sweeps", spec, GF_BATCH_SWEEP_MAX);
    char *key = trim_copy(spec, (size_t)(eq - spec));
    if (key == NULL)
        return GF_ERROR(err, GF_ENOMEM, "no memory");
    int rc = GF_OK;
    if (strlen(key) >= sizeof p->sweep[0].key || gf_case_find_key(key) == NULL)
        rc = GF_ERROR(err, GF_EINVAL, "sweep key '%s' is not a case key (gyroflume case --keys lists them)", key);
    for (int k = 0; rc == GF_OK && k < p->nsweep; k++)
        if (strcmp(p->sweep[k].key, key) == 0)
            rc = GF_ERROR(err, GF_EINVAL, "sweep key '%s' is swept twice", key);
    if (rc) {
        free(key);
        return rc;
    }
    gf_sweep *s = &p->sweep[p->nsweep];
    memset(s, 0, sizeof *s);
    snprintf(s->key, sizeof s->key, "%s", key);
    const char *v = eq + 1;
    for (;;) {
        const char *comma = strchr(v, ',');
        size_t n = comma ? (size_t)(comma - v) : strlen(v);
        char *val = trim_copy(v, n);
        if (val == NULL) {
            rc = GF_ERROR(err, GF_ENOMEM, "no memory");
            break;
        }
        if (*val == '\0') {
            free(val);
            rc = GF_ERROR(err, GF_EINVAL, "sweep '%s': empty value in the list of %s", spec, key);
            break;
        }
        if (s->nvalue >= GF_BATCH_VALUE_MAX) {
            free(val);
            rc = GF_ERROR(err, GF_EINVAL, "sweep of %s: at most %d values", key, GF_BATCH_VALUE_MAX);
            break;
        }
        s->value[s->nvalue++] = val;
        if (!comma)
            break;
        v = comma + 1;
    }
    free(key);
    if (rc) {
        for (int k = 0; k < s->nvalue; k++)
            free(s->value[k]);
        memset(s, 0, sizeof *s);
        return rc;
    }
    p->nsweep++;
    p->nmember *= s->nvalue;
    return GF_OK;
}

int gf_batch_plan_add_list(gf_batch_plan *p, const char *list, gf_error *err)
{
    const char *s = list;
    while (s && *s) {
        const char *semi = strchr(s, ';');
        size_t n = semi ? (size_t)(semi - s) : strlen(s);
        char *one = trim_copy(s, n);
        if (one == NULL)
            return GF_ERROR(err, GF_ENOMEM, "no memory");
        int rc = *one ? gf_batch_plan_add(p, one, err) : GF_OK;
        free(one);
        if (rc)
            return rc;
        s = semi ? semi + 1 : NULL;
    }
    return GF_OK;
}

void gf_batch_member_indices(const gf_batch_plan *p, long m, int *idx)
{
    for (int k = p->nsweep - 1; k >= 0; k--) {
        idx[k] = (int)(m % p->sweep[k].nvalue);
        m /= p->sweep[k].nvalue;
    }
}

int gf_batch_member_override(const gf_batch_plan *p, long m, int k, char *buf, size_t size)
{
    int idx[GF_BATCH_SWEEP_MAX];
    gf_batch_member_indices(p, m, idx);
    return snprintf(buf, size, "%s=%s", p->sweep[k].key, p->sweep[k].value[idx[k]]) >= (int)size;
}

void gf_batch_member_name(const gf_batch_plan *p, long m, char *buf, size_t size)
{
    int idx[GF_BATCH_SWEEP_MAX];
    gf_batch_member_indices(p, m, idx);
    size_t n = (size_t)snprintf(buf, size, "%03ld", m);
    for (int k = 0; k < p->nsweep && n + 2 < size; k++) {
        const char *key = strchr(p->sweep[k].key, '.');
        key = key ? key + 1 : p->sweep[k].key;
        char part[300];
        snprintf(part, sizeof part, "_%s-%s", key, p->sweep[k].value[idx[k]]);
        for (char *c = part + 1; *c; c++)
            if (!(isalnum((unsigned char)*c) || *c == '.' || *c == '+' || *c == '-'))
                *c = '_';
        n += (size_t)snprintf(buf + n, size - n, "%s", part);
        if (n >= size)
            break;
    }
}

int gf_batch_done(const char *const *lines, int nlines, const char *name, const char *case_hash)
{
    for (int i = 0; i < nlines; i++) {
        gf_jv *v = NULL;
        gf_error e = {0};
        if (gf_jv_parse(lines[i], &v, &e) != GF_OK)
            continue;
        const char *n = gf_jv_string_at(v, "name"), *h = gf_jv_string_at(v, "case_hash");
        const gf_jv *ok = gf_jv_get(v, "ok");
        int done = n && h && ok && ok->type == GF_JV_BOOL && ok->number == 1 && strcmp(n, name) == 0 &&
                   strcmp(h, case_hash) == 0;
        gf_jv_free(&v);
        if (done)
            return 1;
    }
    return 0;
}

const char *gf_batch_result_statistics(const gf_jv *result)
{
    /* sim: "statistics" at the top; run: in "gyro_off" and "gyro_on" */
    const char *flags[3] = {gf_jv_string_at(result, "statistics"), gf_jv_string_at(result, "gyro_off.statistics"),
                            gf_jv_string_at(result, "gyro_on.statistics")};
    const char *found = NULL;
    for (int k = 0; k < 3; k++) {
        if (flags[k] == NULL)
            continue;
        if (strcmp(flags[k], "ok") != 0)
            return flags[k];
        found = flags[k];
    }
    return found;
}

struct gf_batch_queue {
    long ntodo;           /* members not done */
    long *todo;           /* [ntodo] their indices, ascending */
    gf_comm_counter *ctr; /* position in todo of the next member handed out (shared by the ranks) */
};

gf_batch_queue *gf_batch_queue_alloc(const gf_comm *comm, const unsigned char *done, long nmember, gf_error *err)
{
    gf_batch_queue *q = gf_calloc(1, sizeof *q, err);
    if (!q)
        return NULL;
    q->todo = gf_malloc((size_t)nmember + 1, sizeof *q->todo, err);
    q->ctr = q->todo ? gf_comm_counter_alloc(comm, err) : NULL;
    if (!q->ctr) {
        free(q->todo);
        free(q);
        return NULL;
    }
    for (long m = 0; m < nmember; m++)
        if (!done[m])
            q->todo[q->ntodo++] = m;
    return q;
}

long gf_batch_queue_next(gf_batch_queue *q)
{
    long k = gf_comm_counter_next(q->ctr);
    return k >= 0 && k < q->ntodo ? q->todo[k] : -1;
}

void gf_batch_queue_free(gf_batch_queue **q)
{
    if (!q || !*q)
        return;
    gf_comm_counter_free(&(*q)->ctr);
    free((*q)->todo);
    free(*q);
    *q = NULL;
}
