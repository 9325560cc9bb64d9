/* libFuzzer harness for the `gyroflume green` line protocol: the bytes are split into lines and each
 * is read and evaluated by gf_green_line_eval (solver/green/green_line.c), as cmd_green does. Every
 * line must end in finite numbers or an error. As the command by default, each (h, K) pair gets the
 * direct set-up (gf_green_alloc_points for a few points: about 0.1 ms under the sanitizers, each
 * line 10 to 70 us); an input whose first line is `--tables` is evaluated as
 * `gyroflume green --tables`, from the per-frequency tables the BEM uses (0.02 to 0.15 s of set-up
 * a pair under the sanitizers, the time of a few thousand direct inputs). So that the table set-ups
 * do not take the run's time, a --tables input may make a new one (at most MAX_TABLE_SETUPS) only
 * when the table set-ups so far have taken at most TABLE_SHARE (a fifth) of the CPU time since the
 * process's first --tables input; the first --tables input of a process always may, so a finding
 * replays as it was found. The other lines of a --tables input that need a new table set-up are
 * skipped, those on a kept one are evaluated. At most MAX_LINES lines of an input are evaluated
 * (the direct integrals at extreme K h take up to a few ms a line). The set-ups of the last CACHED
 * (h, K) pairs of either kind are kept from input to input (a gf_green is read-only after its alloc
 * and a function of h, K and the choice of tables alone, solver/green/green.h, so a line gives the
 * same values with or without them): the fuzzer's mutations mostly keep h and K. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "solver/green/green.h"
#include "solver/green/green_line.h"

#define MAX_TABLE_SETUPS 1
#define TABLE_SHARE 0.2
#define MAX_LINES 64
#define CACHED 8

static gf_green_lines cache[2][CACHED]; /* [tables][slot]; reachable to the end: not a leak */
static int next_slot[2];
static double t_start = -1.0, t_tables; /* CPU s: at the first --tables input; the table set-ups' total */

static double cpu_seconds(void) { return (double)clock() / CLOCKS_PER_SEC; }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char line[4096];
    size_t i = 0;
    int table_setups = 0, lines = 0, tables = 0;
    if (size >= 9 && !memcmp(data, "--tables", 8) && data[8] == '\n') {
        tables = 1;
        i = 9;
    }
    int table_budget = 0;
    if (tables) {
        double now = cpu_seconds();
        if (t_start < 0.0) t_start = now;
        table_budget = t_tables <= TABLE_SHARE * (now - t_start) ? MAX_TABLE_SETUPS : 0;
    }
    while (i < size && lines < MAX_LINES) {
        size_t n = 0;
        while (i < size && data[i] != '\n' && n < sizeof line - 1) line[n++] = (char)data[i++];
        if (i < size && data[i] == '\n') i++;
        line[n] = '\0';
        if (memchr(line, '\0', n)) continue; /* (a NUL inside: cmd_green's fgets would cut the line there) */
        double h, K;
        char *e;
        h = strtod(line, &e);
        K = strtod(e, NULL);
        gf_green_lines *st = NULL;
        for (int k = 0; k < CACHED && !st; k++)
            if (cache[tables][k].g && h == cache[tables][k].h && K == cache[tables][k].K) st = &cache[tables][k];
        int miss = !st;
        double t0 = 0.0;
        if (miss) { /* a new set-up (or a line refused before one) replaces the oldest */
            if (tables) {
                if (table_setups >= table_budget) continue;
                t0 = cpu_seconds();
            }
            st = &cache[tables][next_slot[tables]];
            st->tables = tables;
        }
        lines++;
        const struct gf_green *before = st->g;
        double out[8];
        gf_error err = {0};
        int rc = gf_green_line_eval(st, line, GF_GREEN_FULL, out, &err);
        if (miss && st->g != before) next_slot[tables] = (next_slot[tables] + 1) % CACHED;
        if (miss && tables) {
            table_setups += st->g != before && st->g;
            t_tables += cpu_seconds() - t0;
        }
        if (rc == GF_OK)
            for (int k = 0; k < 8; k++)
                if (!isfinite(out[k])) abort();
        if (rc == GF_ENUMERIC) abort(); /* a non-finite value: a defect */
    }
    return 0;
}
