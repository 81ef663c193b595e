/*
 * rosenbrock.h -- error-controlled, L-stable Rosenbrock integrator (RODAS4, or the
 * Rosenbrock-W method ROS34PW2: s->method) for the Co-Simulation part of the FMUs generated
 * by CableRobots.
 *
 * Plain C99, no external libraries, no global mutable state: every piece of
 * state lives in an rb_solver, so independent solvers may be used from
 * different threads at the same time.
 *
 * Typical use:
 *     rb_solver *s = rb_create(n);
 *     s->rtol = 1e-6; s->atol = my_atol;            (array of length n)
 *     while (...) {
 *         int rc = rb_advance(s, ctx, rhs, jac, &t, t + dt, x);
 *         if (rc != RB_OK) { ... rb_strerror(rc) ... }
 *     }
 *     rb_free(s);
 * After a discontinuity (e.g. new inputs that change f abruptly) call
 * rb_reset(s) so that the next rb_advance() chooses a fresh step size.
 * A large sparse model can replace the dense LU of the iteration matrix by its own linear
 * solver with rb_set_linear_solver(s, lsetup, lsolve) (see rb_lsetup_fn).
 */
#ifndef CABLEROBOTS_ROSENBROCK_H
#define CABLEROBOTS_ROSENBROCK_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Right-hand side x' = f(t, x).
 * Return 0 on success.  A positive return value is a *recoverable* failure
 * (e.g. the stage value left the model's domain): the step is rejected and
 * retried with a smaller step size; if the step size underflows the solver
 * gives up with RB_RHS_FAILED.  A negative return value is unrecoverable:
 * rb_advance() returns RB_RHS_FAILED immediately.
 * Non-finite values (NaN/Inf) in f, or in the computed step, are treated like a
 * recoverable failure, but end in RB_STEP_TOO_SMALL when h underflows.
 * A failure (any nonzero return or NaN/Inf) at the *start point* of an
 * rb_advance call gives RB_RHS_FAILED at once: no step size can fix it.  A
 * failure at a point reached by an accepted step of the same call makes the
 * solver undo that step and retry it with a smaller one. */
typedef int (*rb_rhs_fn)(void *ctx, double t, const double *x, double *f);

/* Jacobian J = df/dx, dense n*n, column-major (J[i + j*n] = df_i/dx_j) and
 * the partial derivative dfdt = df/dt (length n).  Both arrays are zeroed
 * before the call, so an autonomous model may leave dfdt untouched and a
 * sparse model need only write its non-zeros.  Return 0 on success; any
 * nonzero return (or a non-finite entry) gives RB_JAC_FAILED.
 * jac may be NULL in rb_advance(): J and dfdt are then approximated by
 * forward differences (n + 1 extra evaluations of f per Jacobian). */
typedef int (*rb_jac_fn)(void *ctx, double t, const double *x, double *J, double *dfdt);

/* Optional linear solver (rb_set_linear_solver), e.g. a sparse LU.  When set, rb_advance
 * neither evaluates the Jacobian itself (the rb_jac_fn argument is ignored) nor forms or
 * factors the dense iteration matrix; instead, for every step attempt from (t, x):
 *   lsetup(ctx, t, x, jac_ok, hgamma_inv, dfdt)
 * forms and factors W = I*hgamma_inv - J with J = df/dx(t, x), where hgamma_inv =
 * 1/(h*gamma).  jac_ok = 0: evaluate J afresh at (t, x) and write dfdt = df/dt(t, x)
 * (length n, zeroed before the call; it counts as a Jacobian evaluation, njev).  jac_ok = 1:
 * reuse the J of its last jac_ok = 0 call (the same (t, x) after a rejected step; with
 * jac_reuse an earlier point); dfdt must be left alone.  Every call counts as one
 * factorisation (nlu); with jac_reuse there is no call while the factors are kept.  Return 0 on success, > 0 when W is singular (the step is retried
 * with a smaller h; RB_SINGULAR when h underflows), < 0 when the Jacobian evaluation
 * failed (RB_JAC_FAILED; so does a non-finite dfdt).
 *   lsolve(ctx, b)
 * overwrites b (length n) with W^{-1} b using the factors of the last successful lsetup.
 * Return 0; nonzero rejects the step like a non-finite result. */
typedef int (*rb_lsetup_fn)(void *ctx, double t, const double *x, int jac_ok, double hgamma_inv,
                            double *dfdt);
typedef int (*rb_lsolve_fn)(void *ctx, double *b);

enum {
    RB_OK = 0,
    RB_STEP_TOO_SMALL = 1, /* step size underflowed (error test / NaN keeps failing) */
    RB_TOO_MANY_STEPS = 2, /* more than max_steps step attempts in one rb_advance call */
    RB_RHS_FAILED = 3,     /* rhs returned < 0, or kept returning > 0 until h underflowed */
    RB_JAC_FAILED = 4,     /* jac returned nonzero or a non-finite entry */
    RB_SINGULAR = 5,       /* iteration matrix I/(h*gamma) - J stayed singular */
    RB_NO_MEMORY = 6,      /* allocation failure */
    RB_BAD_INPUT = 7       /* NULL argument, NaN/Inf in state, tend <= t, bad tolerances */
};

/* The methods (rb_solver.method). */
enum {
    RB_RODAS4 = 0,   /* default: order 4 (embedded 3), 6 stages; a Rosenbrock method, which
                        needs the exact J of the step's start point for its order */
    RB_ROS34PW2 = 1  /* Rang & Angermann 2005: order 3 (embedded 2), 4 stages, a W-method:
                        order 3 for any matrix in place of J, so a lagged J (jac_reuse)
                        costs no order (rosenbrock.c) */
};
#define RB_N_METHODS 2
#define RB_MAX_STAGES 6

typedef struct rb_solver {
    int n;
    int method;           /* RB_RODAS4 (default) or RB_ROS34PW2; after a change with a kept
                             J the factors of W are renewed (they depend on gamma) */
    double rtol;          /* relative tolerance (default 1e-6) */
    const double *atol;   /* absolute tolerance per component (length n), owned by caller;
                             rb_create points it at an internal array filled with 1e-8 */
    double h;             /* current/next step size, persists across rb_advance calls;
                             0 = choose automatically */
    double hmax;          /* 0 = unlimited */
    long max_steps;       /* step attempts per rb_advance call (default 1000000; <= 0 = default) */
    long nsteps, naccepted, nrejected, nfev, njev, nlu;   /* statistics, cumulative */

    /* ---- step-size controller parameters (defaults set by rb_create) ---- */
    double safety;        /* 0.9 */
    double fac_min;       /* 0.2: smallest allowed h_new/h */
    double fac_max;       /* 6.0: largest allowed h_new/h */

    /* ---- diagnostics of the last rb_advance call ---- */
    double h_last;        /* size of the last accepted step */
    double err_last;      /* weighted RMS error estimate of the last accepted step */

    /* ---- Jacobian and LU reuse (opt-in; 0 = plain method: fresh J and LU at every step) ----
     * jac_reuse > 0: J is kept for up to jac_reuse accepted steps, also across rb_advance
     * calls, and the factors of W while h stays the same; df/dt is renewed at every step by
     * a forward difference in t (one more f evaluation).  A step size
     * proposal within [1, h_hold] times the current h keeps h, and the steps to tend are cut
     * into equal pieces, so that the factors can be reused.  A step rejected with a kept J
     * is retried with the same h and a fresh J.  Why this is safe: RODAS4 with a lagged J is
     * a W-method of order 1 in the lag, and its embedded formula has a 13x larger W-defect
     * (sum b_i gamma_i: 0.435 against 0.032 of the solution), so the error estimate
     * over-reports the error of the lag and the error control stays conservative.
     * ROS34PW2 is a W-method: a lagged J (and df/dt, which is then not renewed) costs it no
     * order (solution 3, estimate 2), and a step rejected with a kept J is retried with a
     * fresh J and the step size its error estimate asks for. */
    int jac_reuse;        /* 0 (default): off; > 0: maximum age of J in accepted steps */
    double h_hold;        /* 1.2 */

    /* ---- internal state: do not touch ---- */
    double h_acc;         /* previous accepted step (Gustafsson predictive controller) */
    double err_acc;       /* its error (>= 1e-2) */
    int have_acc;         /* h_acc/err_acc valid */
    int last_rejected;    /* previous step attempt was rejected */
    int jac_kept;         /* J and dfdt (or the linear solver's J) are valid, perhaps lagged */
    long jac_age;         /* accepted steps since J was evaluated */
    int lu_kept;          /* the factors of W belong to the kept J and to h*gamma = lu_hgamma */
    double lu_hgamma;

    /* ---- work arrays, allocated by rb_create ---- */
    double *atol_default; /* n, filled with 1e-8 */
    double *J;            /* n*n Jacobian, column-major */
    double *LU;           /* n*n LU factors of I/(h*gamma) - J */
    int *piv;             /* n pivot rows */
    double *dfdt;         /* n */
    double *f0;           /* n, f(t, x) at the start of the step */
    double *k;            /* RB_MAX_STAGES*n stage increments */
    double *ystage;       /* n */
    double *fstage;       /* n */
    double *xnew;         /* n */
    double *xprev;        /* n, last accepted state before x (roll-back if f fails there) */

    /* ---- optional linear solver, set by rb_set_linear_solver (NULL: dense LU) ---- */
    rb_lsetup_fn lsetup;
    rb_lsolve_fn lsolve;
} rb_solver;

rb_solver *rb_create(int n);     /* NULL on allocation failure or n < 0 */
void rb_free(rb_solver *s);
void rb_reset(rb_solver *s);     /* forget the step size and J (after a discontinuity) */
/* Forget the kept J and LU only (jac_reuse), e.g. after the state was set from elsewhere. */
void rb_forget_jacobian(rb_solver *s);

/* Integrate x from *t to tend (tend > *t), landing exactly on tend.
 * On return *t is the time reached and x the state there (on failure: the
 * last accepted state, so the caller can report or retry). */
int rb_advance(rb_solver *s, void *ctx, rb_rhs_fn rhs, rb_jac_fn jac, double *t, double tend,
               double *x);

const char *rb_strerror(int code);

/* The whole solver state as bytes, for FMU state snapshots: the struct's plain members (step
 * size, controller history, settings, statistics) and the contents of its work arrays.
 * rb_state_save writes rb_state_size(s->n) bytes; rb_state_load restores them into a solver
 * created with the same n (RB_BAD_INPUT otherwise), keeping its own pointers (arrays, atol,
 * linear solver).  A new plain member is covered as it is; a new pointer member must be
 * listed in RB_POINTERS (rosenbrock.c). */
size_t rb_state_size(int n);
void rb_state_save(const rb_solver *s, unsigned char *buf);
int rb_state_load(rb_solver *s, const unsigned char *buf);

/* Use lsetup/lsolve (see rb_lsetup_fn) instead of the built-in dense LU; both NULL restores
 * the dense LU.  Returns RB_OK, or RB_BAD_INPUT (s NULL, or only one of them given). */
int rb_set_linear_solver(rb_solver *s, rb_lsetup_fn lsetup, rb_lsolve_fn lsolve);

/* The dense LU of rb_advance, for callers that need it (e.g. as the fallback of a sparse
 * solver): A (n*n, column-major) is overwritten by its LU factors with partial pivoting
 * (piv: n ints).  rb_lu_factor returns 0, or 1 if a pivot is zero or not finite;
 * rb_lu_solve overwrites b with A^{-1} b. */
int rb_lu_factor(double *A, int *piv, int n);
void rb_lu_solve(const double *LU, const int *piv, int n, double *b);

/* The coefficients of RODAS4 exactly as used by rb_advance, in the
 * rodas.f formulation described at the top of rosenbrock.c (for tests and
 * documentation).  Any pointer may be NULL.  a and c are 6x6 row-major
 * (a[i*6 + j] = a_ij).  Returns the number of stages (6). */
int rb_tableau(double *gamma, double *alpha, double *d, double *a, double *c, double *b);

/* The same for any method (RB_RODAS4, RB_ROS34PW2), and e: the weights of the error estimate
 * (err = sum_i e_i k_i).  Arrays of RB_MAX_STAGES entries, a and c RB_MAX_STAGES^2 row-major
 * (a[i*RB_MAX_STAGES + j]); entries past the method's stages are 0.  Returns the number of
 * stages, or 0 for an unknown method. */
int rb_method_tableau(int method, double *gamma, double *alpha, double *d, double *a, double *c,
                      double *b, double *e);

#ifdef __cplusplus
}
#endif

#endif /* CABLEROBOTS_ROSENBROCK_H */
