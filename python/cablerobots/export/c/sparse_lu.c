/*
 * sparse_lu.c -- static-pattern, static-pivot sparse LU (see sparse_lu.h).
 *
 * Left-looking column LU: column j of F is scattered into a dense work vector x, the
 * already factored columns k < j with U[k, j] != 0 are applied in increasing k
 * (x[i] -= L[i, k] * x[k] for the rows i > k of L[:, k]), then x is gathered back: rows
 * above the diagonal are U[:, j], the diagonal is the pivot, and the rows below, divided by
 * the pivot, are L[:, j].  Increasing k is a valid order because x[k] receives updates only
 * from columns k' < k, and every position an update touches is in the (fill-closed) pattern.
 * The flop count is that of the symbolic factorisation: per column k, |L_k| divisions and
 * 2 |L_k| |U_k| for the updates it takes part in.
 */
#include "sparse_lu.h"

#include <math.h>

int slu_factor(const slu_pattern *p, double *val, double *work, double pivot_tol)
{
    const int n = p->n;
    const int *colptr = p->colptr, *rowind = p->rowind, *diag = p->diag;
    int j, q, r;
    for (j = 0; j < n; ++j) {
        const int start = colptr[j], end = colptr[j + 1], dj = diag[j];
        double pivot, colmax = 0.0, inv;
        int bad;
        for (q = start; q < end; ++q)
            work[rowind[q]] = val[q];
        /* rows above the diagonal: U[k, j], final once the columns before k are applied */
        for (q = start; q < dj; ++q) {
            const int k = rowind[q];
            const double xk = work[k];
            if (xk != 0.0)
                for (r = diag[k] + 1; r < colptr[k + 1]; ++r)
                    work[rowind[r]] -= val[r] * xk;
        }
        for (q = start; q < end; ++q) {
            const double a = fabs(work[rowind[q]]);
            if (a > colmax || a != a)
                colmax = a;
        }
        pivot = work[j];
        bad = !isfinite(colmax) || !isfinite(pivot) || !(fabs(pivot) > 0.0) ||
              fabs(pivot) < pivot_tol * colmax;
        if (bad) {
            for (q = start; q < end; ++q)
                work[rowind[q]] = 0.0;
            return j + 1;
        }
        inv = 1.0 / pivot;
        for (q = start; q < end; ++q) {
            const int i = rowind[q];
            val[q] = q > dj ? work[i] * inv : work[i];
            work[i] = 0.0;
        }
    }
    return 0;
}

void slu_solve(const slu_pattern *p, const double *val, double *b, double *work)
{
    const int n = p->n;
    const int *colptr = p->colptr, *rowind = p->rowind, *diag = p->diag, *perm = p->perm;
    int k, q;
    for (k = 0; k < n; ++k)
        work[k] = b[perm[k]];
    /* L y = P b (unit lower, by columns) */
    for (k = 0; k < n; ++k) {
        const double yk = work[k];
        if (yk != 0.0)
            for (q = diag[k] + 1; q < colptr[k + 1]; ++q)
                work[rowind[q]] -= val[q] * yk;
    }
    /* U z = y (by columns, from the last) */
    for (k = n - 1; k >= 0; --k) {
        const double zk = work[k] / val[diag[k]];
        work[k] = zk;
        if (zk != 0.0)
            for (q = colptr[k]; q < diag[k]; ++q)
                work[rowind[q]] -= val[q] * zk;
    }
    for (k = 0; k < n; ++k)
        b[perm[k]] = work[k];
}
