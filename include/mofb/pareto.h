/*
 * libmofb — the Pareto toolkit: non-dominated filtering, quality indicators and weight
 * generators.
 *
 * Every objective is MAXIMISED. A point set is passed as (points, num_points, dim): a
 * row-major array of num_points * dim doubles. Values must be finite (NaN or infinity fails
 * with MOFB_EINVAL). Definitions follow morl-baselines / moocore (docs/metrics.md):
 *
 *   dominates(a, b)   a >= b in every objective and a > b in at least one.
 *   hypervolume       Lebesgue measure of the union of the boxes [ref, p]; points that do not
 *                     strictly dominate ref (p_i > ref_i for all i) contribute nothing.
 *   IGD               (1/|R|) sum_{r in R} min_{a in F} ||r - a||_2
 *   IGD+              (1/|R|) sum_{r in R} min_{a in F} sqrt(sum_i max(r_i - a_i, 0)^2)
 *   EUM               mean_{w in W} max_{a in F} w . a
 *   MUL               max_{w in W} [ max_{r in R} w . r - max_{a in F} w . a ]
 *   sparsity          (PGMORL) sum_j sum_k (sorted_j[k+1] - sorted_j[k])^2 / (|F| - 1); 0 if |F| <
 * 2 cardinality       number of distinct non-dominated points recovered         number of reference
 * points r with some a in F such that |a_i - r_i| <= tolerance in every objective
 *
 * All functions are pure and thread-safe; inputs are only read during the call.
 */
#ifndef MOFB_PARETO_H
#define MOFB_PARETO_H

#include "common.h"
#include "errors.h"

MOFB_BEGIN_DECL

/* Writes the non-dominated subset of `points`, duplicates removed (the first occurrence of each
 * point is kept, in input order). *num_out receives the number of points kept; out receives
 * them row by row and must hold out_len >= num_kept * dim values. Pass out = NULL, out_len = 0
 * to query the count only; a too-small out fails with MOFB_ERANGE and still sets *num_out. */
MOFB_API mofb_status mofb_pareto_filter(double *out, size_t out_len, size_t *num_out,
                                        const double *points, size_t num_points, size_t dim);

/* Exact hypervolume (the WFG algorithm) of `points` against the reference point `ref`
 * (ref_len == dim). Any dim >= 1 is accepted; the cost grows quickly beyond 6 objectives.
 * An empty set has hypervolume 0. */
MOFB_API mofb_status mofb_pareto_hypervolume(double *out, const double *points, size_t num_points,
                                             size_t dim, const double *ref, size_t ref_len);

/* Inverted generational distance of `front` to `reference` (both with `dim` objectives,
 * reference non-empty; an empty front gives +infinity). */
MOFB_API mofb_status mofb_pareto_igd(double *out, const double *front, size_t num_front,
                                     const double *reference, size_t num_reference, size_t dim);

/* IGD+ (Ishibuchi et al. 2015) of `front` to `reference`, for maximisation. */
MOFB_API mofb_status mofb_pareto_igd_plus(double *out, const double *front, size_t num_front,
                                          const double *reference, size_t num_reference,
                                          size_t dim);

/* Expected utility metric under linear utilities over `weights` (num_weights rows of dim
 * values, each >= 0). Front and weights must be non-empty (MOFB_ERANGE). */
MOFB_API mofb_status mofb_pareto_eum(double *out, const double *front, size_t num_front,
                                     const double *weights, size_t num_weights, size_t dim);

/* Maximum utility loss of `front` against `reference` under linear utilities over `weights`.
 * Front, reference and weights must be non-empty (MOFB_ERANGE). */
MOFB_API mofb_status mofb_pareto_mul(double *out, const double *front, size_t num_front,
                                     const double *reference, size_t num_reference,
                                     const double *weights, size_t num_weights, size_t dim);

/* PGMORL sparsity of the given points (pass a filtered front, as morl-baselines does). */
MOFB_API mofb_status mofb_pareto_sparsity(double *out, const double *points, size_t num_points,
                                          size_t dim);

/* Number of distinct non-dominated points. */
MOFB_API mofb_status mofb_pareto_cardinality(size_t *out, const double *points, size_t num_points,
                                             size_t dim);

/* Number of reference points matched by some front point within `tolerance` (>= 0) in every
 * objective (the seed paper's recovery count k of N, docs/extraction.md, uses tolerance
 * 1e-4). */
MOFB_API mofb_status mofb_pareto_recovered(size_t *out, const double *front, size_t num_front,
                                           const double *reference, size_t num_reference,
                                           size_t dim, double tolerance);

/* --- Weight generators -------------------------------------------------------------------- */
/* Weights are non-negative and each row sums to exactly 1.0 when summed left to right. */

/* num_weights (>= 2) evenly spaced weights for 2 objectives: row i is
 * (i / (num_weights - 1), 1 - i / (num_weights - 1)). out_len must be 2 * num_weights. */
MOFB_API mofb_status mofb_weights_evenly_spaced(double *out, size_t out_len, size_t num_weights);

/* Number of points of the simplex lattice with `divisions` steps in `dim` objectives:
 * C(divisions + dim - 1, dim - 1). Fails with MOFB_ERANGE if that exceeds 10^8. */
MOFB_API mofb_status mofb_weights_simplex_lattice_count(size_t *out, size_t dim,
                                                        uint32_t divisions);

/* The simplex lattice (Das-Dennis grid): every weight (k_1, ..., k_dim) / divisions with
 * integers k_i >= 0 summing to divisions, enumerated in lexicographic order of (k_1, k_2, ...)
 * from (0, ..., 0, divisions). out_len must be dim * count. */
MOFB_API mofb_status mofb_weights_simplex_lattice(double *out, size_t out_len, size_t dim,
                                                  uint32_t divisions);

/* num_weights weights drawn uniformly from the simplex (Dirichlet(1), as the gaps between
 * sorted uniform cuts), deterministically from `seed`: the same seed gives bit-identical
 * weights on every platform (no transcendental functions are involved).
 * out_len == num_weights * dim. */
MOFB_API mofb_status mofb_weights_random(double *out, size_t out_len, size_t num_weights,
                                         size_t dim, uint64_t seed);

MOFB_END_DECL

#endif /* MOFB_PARETO_H */
