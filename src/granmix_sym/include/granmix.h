/* granmix.h: the C interface of granmix_sym (homogeneous cooling state of granular mixtures).

   Link:   cc -I"$(python -c 'import granmix_sym; print(granmix_sym.c_include_dir())')" \
              prog.c "$(python -c 'import granmix_sym; print(granmix_sym.c_library())')" -lm
   (or -L<dir> -l:<file name> with an rpath; the library has no other dependency than libm.)

   Every function is thread-safe and reentrant: no global state; all memory is the caller's
   (arrays in, arrays out, a caller-provided workspace of GRANMIX_HCS_WORK_LENGTH(s) doubles),
   nothing is allocated per mixture. Species counts 1 <= s <= GRANMIX_MAX_SPECIES.

   The solver is the one of granmix_sym.hcs (docs/hcs.md): unknowns y_i = ln gamma_i (the
   species of largest mole fraction is the reference), the generated cooling rates and
   Jacobians of Eqs. 3.17-3.24, safeguarded Newton (step cap, Armijo backtracking), the Sonine
   approximations warm-started from the Maxwellian solution. Results equal hcs(...,
   backend="numpy") to 1e-13 relative (tests/test_hcs_c.py). */
#ifndef GRANMIX_H
#define GRANMIX_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GRANMIX_ABI_VERSION 1
#define GRANMIX_MAX_SPECIES 64

/* approximation argument */
enum granmix_approximation {
    GRANMIX_MAXWELLIAN = 0,  /* a2 = 0, zeta_i^(0) of Eq. 3.18 */
    GRANMIX_SONINE_3_21 = 1, /* a2 from Eq. 3.21 in zeta_i* of Eq. 3.17 */
    GRANMIX_SONINE_3_24 = 2  /* a2 from Eq. 3.24 in zeta_i* of Eq. 3.17 */
};

/* per-mixture status (granmix_sym.hcs.newton.Status) */
enum granmix_status {
    GRANMIX_CONVERGED = 0,
    GRANMIX_MAX_ITERATIONS = 1,
    GRANMIX_LINE_SEARCH = 2,
    GRANMIX_NON_FINITE = 3,
    GRANMIX_NO_PROGRESS = 4
};

/* return value of the calls: GRANMIX_OK, or a bad argument (nothing written) */
enum granmix_error {
    GRANMIX_OK = 0,
    GRANMIX_ERR_APPROXIMATION = -1, /* not one of enum granmix_approximation */
    GRANMIX_ERR_SPECIES = -2,       /* s outside 1..GRANMIX_MAX_SPECIES */
    GRANMIX_ERR_DIMENSION = -3,     /* d not an integer >= 1 */
    GRANMIX_ERR_COUNT = -4,         /* n < 0 */
    GRANMIX_ERR_NULL = -5,          /* a required pointer is NULL */
    GRANMIX_ERR_ITERATIONS = -6,    /* max_iterations < 0 */
    GRANMIX_ERR_TOLERANCE = -7,     /* warm_start_tol negative or not finite */
    GRANMIX_ERR_WORKSPACE = -8,     /* work_length < GRANMIX_HCS_WORK_LENGTH(s) */
    GRANMIX_ERR_MASSES = -9,        /* a mass not finite and > 0 */
    GRANMIX_ERR_DIAMETERS = -10,    /* a diameter not finite and > 0 */
    GRANMIX_ERR_FRACTIONS = -11,    /* a fraction < 0 or not finite, or their sum not 1 +- 1e-12 */
    GRANMIX_ERR_ALPHA = -12,        /* alpha_ij outside [0, 1] or not symmetric */
    GRANMIX_ERR_CHI = -13           /* chi_ij not finite and > 0 */
};

/* Doubles of the workspace one solve needs (an upper bound; any larger buffer works). */
#define GRANMIX_HCS_WORK_LENGTH(s) \
    (18 * ((s) * (s) + 1) + 11 * (s) * (s) + 36 * (s) + 4 + 4 * (s) * ((s) - 1))

/* GRANMIX_HCS_WORK_LENGTH(s) and GRANMIX_MAX_SPECIES as functions (for other languages) */
size_t granmix_hcs_work_length(int s);
int granmix_max_species(void);

/* Defaults of granmix_sym.hcs.solve */
#define GRANMIX_HCS_MAX_ITERATIONS 60
#define GRANMIX_HCS_WARM_START_TOL 1e-3

/* The HCS of one mixture of s species in d dimensions.

   masses, diameters, fractions: s values each (masses and diameters in any consistent units;
     fractions x_i >= 0 summing to 1 within 1e-12);
   alpha: s*s coefficients of restitution alpha_ij, row-major, symmetric, in [0, 1];
   chi:   s*s pair correlations at contact chi_ij, row-major (the CFD code's own, e.g. Eq. 3.25),
          or NULL for a dilute gas (chi_ij = 1);
   work:  GRANMIX_HCS_WORK_LENGTH(s) doubles (work_length: their number).
   Outputs (s values for gamma and a2; any output pointer may be NULL when not wanted):
   gamma_i = T_i/T (sum_i x_i gamma_i = 1), the second Sonine coefficients a2_i (0 for
   GRANMIX_MAXWELLIAN), zeta* (Eq. 3.8, reduced as in Eq. 3.13), the relative residual of
   Eq. 3.11 (docs/hcs.md) and the status (enum granmix_status; converged means status
   GRANMIX_CONVERGED and residual <= 1e-13). Non-finite results have status GRANMIX_NON_FINITE.
   Returns GRANMIX_OK or a negative enum granmix_error (then no output is written). */
int granmix_hcs(int approximation, int d, int s, const double *masses, const double *diameters,
                const double *fractions, const double *alpha, const double *chi,
                double *work, size_t work_length, double *gamma, double *a2, double *zeta,
                double *residual, int *status);

/* Layout of the rows of granmix_hcs_rows (per mixture, P = s(s-1) ordered cross pairs,
   i-major, j ascending): x (s), m_i/m_bar (s), w_ii zeta0_ii (s), w_ij, q_ij, e_ij, c_ij
   (P each) and, for the Sonine approximations, the self-pair values rhs_ratio, w_ii
   sonine_self, w_ii sonine_partner, w_ii zeta1_self, w_ii zeta1_partner (s each);
   granmix_sym.hcs.problem documents the quantities. */
#define GRANMIX_HCS_ROW_LENGTH(s, approximation) \
    (3 * (s) + 4 * (s) * ((s) - 1) + ((approximation) != GRANMIX_MAXWELLIAN ? 5 * (s) : 0))
/* state per mixture: zeta (s), terms (s), weight (s), a2 (s), a2 residual (1), jac (s*s) */
#define GRANMIX_HCS_STATE_LENGTH(s) (4 * (s) + 1 + (s) * (s))

/* The Newton outcome of n prepared mixtures (the engine under granmix_hcs and the Python
   backend granmix_sym.hcs.c_backend): data (n rows of GRANMIX_HCS_ROW_LENGTH), species
   reordered so that the reference is last; outputs y (n x s, unnormalised ln gamma),
   state (n x GRANMIX_HCS_STATE_LENGTH(s)), status, iterations and relative residual (n).
   work: GRANMIX_HCS_WORK_LENGTH(s) doubles, used for every mixture in turn. */
int granmix_hcs_rows(int approximation, int d, int s, long n, const double *data,
                     int max_iterations, double warm_start_tol, double *work,
                     size_t work_length, double *y, double *state, signed char *status,
                     int *iterations, double *residual);

#ifdef __cplusplus
}
#endif

#endif
