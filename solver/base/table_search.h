#ifndef GF_TABLE_SEARCH_H
#define GF_TABLE_SEARCH_H

/* The interval of an increasing table that holds a value: for x[0..n-1] increasing (n >= 2),
 * the index lo in [0, n - 2] with x[lo] <= v < x[lo + 1] when x[0] <= v < x[n - 1] (bisection,
 * O(log n) comparisons); 0 for v below x[0] and n - 2 for v at or above x[n - 1], so that
 * x[lo], x[lo + 1] is always an interval of the table (callers that hold the ends do so before). */
int gf_table_interval(const double *x, int n, double v);

#endif
