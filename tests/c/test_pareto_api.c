/* The Pareto toolkit (pareto.h): argument validation, hand-computed values, and brute-force
 * cross-checks of the non-dominated filter and the hypervolume on small random sets. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <mofb.h>

#include "expect.h"

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

/* The 3-point example computed by hand (every objective maximised):
 *   front     F = (0,2) (2,2) (3,1)
 *   reference R = (0,3) (2,2) (3,0)
 *   weights   W = (1,0) (0,1) (0.5,0.5)
 * IGD:  r=(0,3) -> nearest (0,2) at 1; r=(2,2) -> 0; r=(3,0) -> (3,1) at 1      => 2/3
 * IGD+: r=(0,3) -> shortfall 1 (from (0,2) or (2,2)); (2,2) -> 0; (3,0) -> 0   => 1/3
 * EUM:  w=(1,0) -> 3; w=(0,1) -> 2; w=(.5,.5) -> 2                              => 7/3
 * MUL:  R's best: 3, 3, 2; F's best: 3, 2, 2; losses 0, 1, 0                    => 1
 * sparsity(F): objective 0 sorted 0,2,3 -> 4+1; objective 1 sorted 1,2,2 -> 1+0 => 6/2 = 3
 * cardinality(F): (0,2) is dominated by (2,2)                                    => 2
 * recovered(F, R): tolerance 0 -> only (2,2); tolerance 1 -> all three           => 1, 3 */
static const double kF[6] = {0, 2, 2, 2, 3, 1};
static const double kR[6] = {0, 3, 2, 2, 3, 0};
static const double kW[6] = {1, 0, 0, 1, 0.5, 0.5};

static const double kNan[4] = {1, NAN, 2, 3};
static const double kInf[4] = {1, 2, INFINITY, 3};
static const double kNegInf[4] = {-INFINITY, 2, 1, 3};

/* --- Non-dominated filter ------------------------------------------------------------------ */

static void test_filter_errors(void **state) {
  double out[16];
  size_t num = 99;
  const double pts[4] = {1, 2, 2, 1};
  (void)state;
  expect_error(mofb_pareto_filter(out, 16, NULL, pts, 2, 2), MOFB_EINVAL, "num_out");
  expect_error(mofb_pareto_filter(out, 16, &num, pts, 2, 0), MOFB_EINVAL, "dim");
  assert_int_equal(num, 0);
  expect_error(mofb_pareto_filter(out, 16, &num, NULL, 2, 2), MOFB_EINVAL, "points");
  expect_error(mofb_pareto_filter(out, 16, &num, NULL, 1, 1), MOFB_EINVAL, "points is NULL");
  expect_error(mofb_pareto_filter(out, 16, &num, kNan, 2, 2), MOFB_EINVAL, "points[1]");
  expect_error(mofb_pareto_filter(out, 16, &num, kInf, 2, 2), MOFB_EINVAL, "points[2]");
  expect_error(mofb_pareto_filter(out, 16, &num, kNegInf, 4, 1), MOFB_EINVAL, "not finite");
  expect_error(mofb_pareto_filter(out, 16, &num, pts, ((size_t)-1) / 2 + 1, 2), MOFB_ERANGE,
               "overflows");
  expect_error(mofb_pareto_filter(NULL, 4, &num, pts, 2, 2), MOFB_EINVAL, "out");
  assert_int_equal(num, 2);
  num = 0;
  expect_error(mofb_pareto_filter(out, 3, &num, pts, 2, 2), MOFB_ERANGE, "out_len");
  assert_int_equal(num, 2);
  num = 0;
  expect_error(mofb_pareto_filter(out, 0, &num, pts, 2, 2), MOFB_ERANGE, "need 4");
  assert_int_equal(num, 2);
}

static void test_filter_values(void **state) {
  /* Duplicates, dominated points, weak dominance and a point on an axis. */
  static const double pts[] = {
      1, 2,   /* kept */
      2, 1,   /* kept */
      1, 2,   /* duplicate of 0 */
      0, 0,   /* dominated */
      2, 1,   /* duplicate of 1 */
      1, 1,   /* dominated by 0 and 1 */
      3, 0,   /* kept */
      1, 1.5, /* dominated by 0 */
      0, 2,   /* weakly dominated by 0 */
  };
  static const double expected[] = {1, 2, 2, 1, 3, 0};
  double out[18];
  size_t num = 0, card = 0, i;
  (void)state;
  for (i = 0; i < ARRAY_LEN(out); ++i) out[i] = -7.0;
  expect_ok(mofb_pareto_filter(NULL, 0, &num, pts, 9, 2));
  assert_int_equal(num, 3);
  num = 0;
  expect_ok(mofb_pareto_filter(out, 6, &num, pts, 9, 2));
  assert_int_equal(num, 3);
  for (i = 0; i < 6; ++i) expect_double_eq(out[i], expected[i]);
  /* A bigger buffer: the tail is untouched. */
  expect_ok(mofb_pareto_filter(out, 18, &num, pts, 9, 2));
  assert_int_equal(num, 3);
  expect_double_eq(out[6], -7.0);
  expect_ok(mofb_pareto_cardinality(&card, pts, 9, 2));
  assert_int_equal(card, 3);

  /* Only duplicates: one survives. */
  {
    static const double same[] = {5, 5, 5, 5, 5, 5};
    expect_ok(mofb_pareto_filter(out, 6, &num, same, 3, 2));
    assert_int_equal(num, 1);
    expect_double_eq(out[0], 5.0);
  }
  /* Empty input. */
  num = 9;
  expect_ok(mofb_pareto_filter(NULL, 0, &num, NULL, 0, 3));
  assert_int_equal(num, 0);
  /* One dimension: the maximum, first occurrence. */
  {
    static const double one[] = {3, -1, 7, 7, 2};
    expect_ok(mofb_pareto_filter(out, 1, &num, one, 5, 1));
    assert_int_equal(num, 1);
    expect_double_eq(out[0], 7.0);
  }
  /* -0.0 and 0.0 are the same value. */
  {
    const double zeros[] = {0.0, 1.0, -0.0, 1.0};
    expect_ok(mofb_pareto_filter(out, 4, &num, zeros, 2, 2));
    assert_int_equal(num, 1);
  }
}

/* A tiny deterministic generator for the cross-checks. */
static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static unsigned rng_below(unsigned n) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return (unsigned)(rng_state % n);
}

static int dominates(const double *a, const double *b, size_t dim) {
  size_t i;
  int better = 0;
  for (i = 0; i < dim; ++i) {
    if (a[i] < b[i]) return 0;
    if (a[i] > b[i]) better = 1;
  }
  return better;
}

static int equal_points(const double *a, const double *b, size_t dim) {
  size_t i;
  for (i = 0; i < dim; ++i) {
    if (a[i] != b[i]) return 0;
  }
  return 1;
}

static void test_filter_brute_force(void **state) {
  int trial;
  (void)state;
  for (trial = 0; trial < 300; ++trial) {
    const size_t dim = 1 + rng_below(4);
    const size_t n = rng_below(13);
    double pts[13 * 4], out[13 * 4], expected[13 * 4];
    size_t i, j, kept = 0, num = 0, card = 0;
    for (i = 0; i < n * dim; ++i) pts[i] = (double)rng_below(4) - 1.0;
    for (i = 0; i < n; ++i) {
      int keep = 1;
      for (j = 0; j < n && keep; ++j) {
        if (j == i) continue;
        if (dominates(pts + j * dim, pts + i * dim, dim)) keep = 0;
        if (j < i && equal_points(pts + j * dim, pts + i * dim, dim)) keep = 0;
      }
      if (keep) memcpy(expected + kept++ * dim, pts + i * dim, dim * sizeof(double));
    }
    expect_ok(mofb_pareto_filter(out, n * dim, &num, pts, n, dim));
    assert_int_equal(num, kept);
    if (kept != 0) assert_memory_equal(out, expected, kept * dim * sizeof(double));
    expect_ok(mofb_pareto_cardinality(&card, pts, n, dim));
    assert_int_equal(card, kept);
  }
}

/* --- Hypervolume --------------------------------------------------------------------------- */

static void test_hypervolume_errors(void **state) {
  double hv = -1.0;
  const double pts[4] = {1, 2, 2, 1};
  const double ref[3] = {0, 0, 0};
  const double ref_nan[2] = {0, NAN};
  const double ref_inf[2] = {-INFINITY, 0};
  (void)state;
  expect_error(mofb_pareto_hypervolume(NULL, pts, 2, 2, ref, 2), MOFB_EINVAL, "out");
  expect_error(mofb_pareto_hypervolume(&hv, NULL, 2, 2, ref, 2), MOFB_EINVAL, "points");
  expect_error(mofb_pareto_hypervolume(&hv, pts, 2, 0, ref, 0), MOFB_EINVAL, "dim");
  expect_error(mofb_pareto_hypervolume(&hv, kNan, 2, 2, ref, 2), MOFB_EINVAL, "points[1]");
  expect_error(mofb_pareto_hypervolume(&hv, kInf, 2, 2, ref, 2), MOFB_EINVAL, "points[2]");
  expect_error(mofb_pareto_hypervolume(&hv, kNegInf, 2, 2, ref, 2), MOFB_EINVAL, "points[0]");
  expect_error(mofb_pareto_hypervolume(&hv, pts, 2, 2, NULL, 2), MOFB_EINVAL, "ref");
  expect_error(mofb_pareto_hypervolume(&hv, pts, 2, 2, ref, 1), MOFB_ERANGE, "ref_len");
  expect_error(mofb_pareto_hypervolume(&hv, pts, 2, 2, ref, 3), MOFB_ERANGE,
               "ref_len is 3, expected 2");
  expect_error(mofb_pareto_hypervolume(&hv, pts, 2, 2, NULL, 0), MOFB_ERANGE, "ref_len");
  expect_error(mofb_pareto_hypervolume(&hv, pts, 2, 2, ref_nan, 2), MOFB_EINVAL, "ref[1]");
  expect_error(mofb_pareto_hypervolume(&hv, pts, 2, 2, ref_inf, 2), MOFB_EINVAL, "ref[0]");
  expect_error(mofb_pareto_hypervolume(&hv, NULL, 0, 2, ref_nan, 2), MOFB_EINVAL, "not finite");
  expect_error(mofb_pareto_hypervolume(&hv, pts, ((size_t)-1) / 2 + 1, 2, ref, 2), MOFB_ERANGE,
               "points");
  expect_double_eq(hv, -1.0); /* never written by a failing call */
}

static void test_hypervolume_values(void **state) {
  double hv = -1.0;
  const double two[4] = {1, 2, 2, 1};
  const double origin[3] = {0, 0, 0};
  (void)state;
  expect_ok(mofb_pareto_hypervolume(&hv, two, 2, 2, origin, 2));
  expect_double_eq(hv, 3.0);
  {
    const double ref[2] = {-1, -1};
    expect_ok(mofb_pareto_hypervolume(&hv, two, 2, 2, ref, 2));
    expect_double_eq(hv, 8.0); /* 2x3 + 3x2 - 2x2 */
  }
  /* Empty set and points that do not strictly dominate ref. */
  expect_ok(mofb_pareto_hypervolume(&hv, NULL, 0, 2, origin, 2));
  expect_double_eq(hv, 0.0);
  {
    const double on_axis[4] = {1, 0, 0, 5};
    expect_ok(mofb_pareto_hypervolume(&hv, on_axis, 2, 2, origin, 2));
    expect_double_eq(hv, 0.0);
    {
      const double below[4] = {-1, 5, 5, -1};
      expect_ok(mofb_pareto_hypervolume(&hv, below, 2, 2, origin, 2));
      expect_double_eq(hv, 0.0);
    }
  }
  /* Duplicates and dominated points add nothing. */
  {
    const double messy[10] = {1, 2, 2, 1, 1, 2, 0.5, 0.5, 2, 1};
    expect_ok(mofb_pareto_hypervolume(&hv, messy, 5, 2, origin, 2));
    expect_double_eq(hv, 3.0);
  }
  /* 1-D: the largest gain. */
  {
    const double line[3] = {3, 5, 2};
    const double ref1[1] = {1};
    expect_ok(mofb_pareto_hypervolume(&hv, line, 3, 1, ref1, 1));
    expect_double_eq(hv, 4.0);
  }
  /* 3-D: three boxes of volume 2 overlapping pairwise in 1 and all together in 1: 6-3+1. */
  {
    const double three[9] = {2, 1, 1, 1, 2, 1, 1, 1, 2};
    expect_ok(mofb_pareto_hypervolume(&hv, three, 3, 3, origin, 3));
    expect_double_eq(hv, 4.0);
    {
      const double unit[3] = {1, 1, 1};
      expect_ok(mofb_pareto_hypervolume(&hv, unit, 1, 3, origin, 3));
      expect_double_eq(hv, 1.0);
    }
  }
  /* The concave Deep Sea Treasure front against [0, -25] (NOTES.md): 1155. */
  {
    const double dst[20] = {1,  -1, 2,  -3,  3,  -5,  5,  -7,  8,   -8,
                            16, -9, 24, -13, 50, -14, 74, -17, 124, -19};
    const double ref[2] = {0, -25};
    expect_ok(mofb_pareto_hypervolume(&hv, dst, 10, 2, ref, 2));
    expect_double_eq(hv, 1155.0);
  }
}

/* Exact hypervolume by inclusion-exclusion over all non-empty subsets (small n only). */
static double hv_inclusion_exclusion(const double *pts, size_t n, size_t dim, const double *ref) {
  double total = 0.0;
  unsigned long mask;
  for (mask = 1; mask < (1ul << n); ++mask) {
    double volume = 1.0;
    int bits = 0;
    size_t d, i;
    for (i = 0; i < n; ++i) bits += (int)((mask >> i) & 1ul);
    for (d = 0; d < dim; ++d) {
      double lo = INFINITY;
      for (i = 0; i < n; ++i) {
        if ((mask >> i) & 1ul) lo = fmin(lo, pts[i * dim + d]);
      }
      volume *= lo > ref[d] ? lo - ref[d] : 0.0;
    }
    total += (bits % 2 == 1) ? volume : -volume;
  }
  return total;
}

static void test_hypervolume_brute_force(void **state) {
  int trial;
  (void)state;
  for (trial = 0; trial < 600; ++trial) {
    const size_t dim = 2 + rng_below(6); /* 2 .. 7 */
    const size_t n = 1 + rng_below(9);   /* 1 .. 9 */
    double pts[9 * 7], ref[7], hv = -1.0;
    size_t i;
    for (i = 0; i < n * dim; ++i) pts[i] = (double)rng_below(7);
    for (i = 0; i < dim; ++i) ref[i] = (double)rng_below(3) - 1.0;
    expect_ok(mofb_pareto_hypervolume(&hv, pts, n, dim, ref, dim));
    /* Integer coordinates: both computations are exact. */
    expect_double_eq(hv, hv_inclusion_exclusion(pts, n, dim, ref));
  }
}

/* --- IGD, IGD+, EUM, MUL, sparsity, cardinality, recovered ------------------------------- */

static void test_distance_indicator_errors(void **state) {
  double v = -1.0;
  (void)state;
  /* IGD */
  expect_error(mofb_pareto_igd(NULL, kF, 3, kR, 3, 2), MOFB_EINVAL, "out");
  expect_error(mofb_pareto_igd(&v, NULL, 3, kR, 3, 2), MOFB_EINVAL, "front");
  expect_error(mofb_pareto_igd(&v, kF, 3, NULL, 3, 2), MOFB_EINVAL, "reference");
  expect_error(mofb_pareto_igd(&v, kF, 3, kR, 0, 2), MOFB_ERANGE, "reference is empty");
  expect_error(mofb_pareto_igd(&v, kF, 3, NULL, 0, 2), MOFB_ERANGE, "reference");
  expect_error(mofb_pareto_igd(&v, kF, 3, kR, 3, 0), MOFB_EINVAL, "dim");
  expect_error(mofb_pareto_igd(&v, kNan, 2, kR, 3, 2), MOFB_EINVAL, "front[1]");
  expect_error(mofb_pareto_igd(&v, kF, 3, kInf, 2, 2), MOFB_EINVAL, "reference[2]");
  expect_error(mofb_pareto_igd(&v, kF, 3, kNegInf, 2, 2), MOFB_EINVAL, "reference[0]");
  /* IGD+ */
  expect_error(mofb_pareto_igd_plus(NULL, kF, 3, kR, 3, 2), MOFB_EINVAL, "out");
  expect_error(mofb_pareto_igd_plus(&v, NULL, 1, kR, 3, 2), MOFB_EINVAL, "front");
  expect_error(mofb_pareto_igd_plus(&v, kF, 3, NULL, 1, 2), MOFB_EINVAL, "reference");
  expect_error(mofb_pareto_igd_plus(&v, kF, 3, kR, 0, 2), MOFB_ERANGE, "reference");
  expect_error(mofb_pareto_igd_plus(&v, kF, 3, kR, 3, 0), MOFB_EINVAL, "dim");
  expect_error(mofb_pareto_igd_plus(&v, kInf, 2, kR, 3, 2), MOFB_EINVAL, "front[2]");
  expect_error(mofb_pareto_igd_plus(&v, kF, 3, kNan, 2, 2), MOFB_EINVAL, "reference[1]");
  expect_double_eq(v, -1.0);
}

static void test_utility_indicator_errors(void **state) {
  double v = -1.0;
  const double negative[4] = {0.5, 0.5, -0.25, 1.25};
  const double nan_w[4] = {0.5, 0.5, NAN, 1.0};
  (void)state;
  /* EUM */
  expect_error(mofb_pareto_eum(NULL, kF, 3, kW, 3, 2), MOFB_EINVAL, "out");
  expect_error(mofb_pareto_eum(&v, NULL, 3, kW, 3, 2), MOFB_EINVAL, "front");
  expect_error(mofb_pareto_eum(&v, kF, 0, kW, 3, 2), MOFB_ERANGE, "front is empty");
  expect_error(mofb_pareto_eum(&v, kF, 3, kW, 0, 2), MOFB_ERANGE, "weights is empty");
  expect_error(mofb_pareto_eum(&v, kF, 3, NULL, 3, 2), MOFB_EINVAL, "weights");
  expect_error(mofb_pareto_eum(&v, kF, 3, kW, 3, 0), MOFB_EINVAL, "dim");
  expect_error(mofb_pareto_eum(&v, kF, 3, negative, 2, 2), MOFB_EINVAL, "negative");
  expect_error(mofb_pareto_eum(&v, kF, 3, nan_w, 2, 2), MOFB_EINVAL, "weights[2]");
  expect_error(mofb_pareto_eum(&v, kInf, 2, kW, 3, 2), MOFB_EINVAL, "front[2]");
  /* MUL */
  expect_error(mofb_pareto_mul(NULL, kF, 3, kR, 3, kW, 3, 2), MOFB_EINVAL, "out");
  expect_error(mofb_pareto_mul(&v, kF, 0, kR, 3, kW, 3, 2), MOFB_ERANGE, "front");
  expect_error(mofb_pareto_mul(&v, kF, 3, kR, 0, kW, 3, 2), MOFB_ERANGE, "reference");
  expect_error(mofb_pareto_mul(&v, kF, 3, kR, 3, kW, 0, 2), MOFB_ERANGE, "weights");
  expect_error(mofb_pareto_mul(&v, NULL, 3, kR, 3, kW, 3, 2), MOFB_EINVAL, "front is NULL");
  expect_error(mofb_pareto_mul(&v, kF, 3, NULL, 3, kW, 3, 2), MOFB_EINVAL, "reference is NULL");
  expect_error(mofb_pareto_mul(&v, kF, 3, kR, 3, NULL, 3, 2), MOFB_EINVAL, "weights is NULL");
  expect_error(mofb_pareto_mul(&v, kF, 3, kR, 3, kW, 3, 0), MOFB_EINVAL, "dim");
  expect_error(mofb_pareto_mul(&v, kF, 3, kR, 3, negative, 2, 2), MOFB_EINVAL, "negative");
  expect_error(mofb_pareto_mul(&v, kF, 3, kR, 3, nan_w, 2, 2), MOFB_EINVAL, "weights[2]");
  expect_error(mofb_pareto_mul(&v, kF, 3, kNan, 2, kW, 3, 2), MOFB_EINVAL, "reference[1]");
  expect_error(mofb_pareto_mul(&v, kNegInf, 2, kR, 3, kW, 3, 2), MOFB_EINVAL, "front[0]");
  expect_double_eq(v, -1.0);
}

static void test_set_indicator_errors(void **state) {
  double v = -1.0;
  size_t n = 99;
  (void)state;
  /* sparsity */
  expect_error(mofb_pareto_sparsity(NULL, kF, 3, 2), MOFB_EINVAL, "out");
  expect_error(mofb_pareto_sparsity(&v, NULL, 3, 2), MOFB_EINVAL, "points");
  expect_error(mofb_pareto_sparsity(&v, kF, 3, 0), MOFB_EINVAL, "dim");
  expect_error(mofb_pareto_sparsity(&v, kNan, 2, 2), MOFB_EINVAL, "points[1]");
  expect_error(mofb_pareto_sparsity(&v, kInf, 4, 1), MOFB_EINVAL, "points[2]");
  /* cardinality */
  expect_error(mofb_pareto_cardinality(NULL, kF, 3, 2), MOFB_EINVAL, "out");
  expect_error(mofb_pareto_cardinality(&n, NULL, 3, 2), MOFB_EINVAL, "points");
  expect_error(mofb_pareto_cardinality(&n, kF, 3, 0), MOFB_EINVAL, "dim");
  expect_error(mofb_pareto_cardinality(&n, kNegInf, 2, 2), MOFB_EINVAL, "points[0]");
  /* recovered */
  expect_error(mofb_pareto_recovered(NULL, kF, 3, kR, 3, 2, 0.0), MOFB_EINVAL, "out");
  expect_error(mofb_pareto_recovered(&n, kF, 3, kR, 3, 2, -1e-9), MOFB_EINVAL, "tolerance");
  expect_error(mofb_pareto_recovered(&n, kF, 3, kR, 3, 2, -1.0), MOFB_EINVAL, "tolerance");
  expect_error(mofb_pareto_recovered(&n, kF, 3, kR, 3, 2, NAN), MOFB_EINVAL, "tolerance");
  expect_error(mofb_pareto_recovered(&n, kF, 3, kR, 3, 2, INFINITY), MOFB_EINVAL, "tolerance");
  expect_error(mofb_pareto_recovered(&n, kF, 3, kR, 3, 2, -INFINITY), MOFB_EINVAL, "tolerance");
  expect_error(mofb_pareto_recovered(&n, NULL, 3, kR, 3, 2, 0.0), MOFB_EINVAL, "front");
  expect_error(mofb_pareto_recovered(&n, kF, 3, NULL, 3, 2, 0.0), MOFB_EINVAL, "reference");
  expect_error(mofb_pareto_recovered(&n, kF, 3, kR, 3, 0, 0.0), MOFB_EINVAL, "dim");
  expect_error(mofb_pareto_recovered(&n, kNan, 2, kR, 3, 2, 0.0), MOFB_EINVAL, "front[1]");
  expect_error(mofb_pareto_recovered(&n, kF, 3, kInf, 2, 2, 0.0), MOFB_EINVAL, "reference[2]");
  expect_double_eq(v, -1.0);
  assert_int_equal(n, 99);
}

static void test_indicator_values(void **state) {
  double v = -1.0;
  size_t n = 0;
  (void)state;
  expect_ok(mofb_pareto_igd(&v, kF, 3, kR, 3, 2));
  expect_near(v, 2.0 / 3.0, 1e-15);
  expect_ok(mofb_pareto_igd_plus(&v, kF, 3, kR, 3, 2));
  expect_near(v, 1.0 / 3.0, 1e-15);
  expect_ok(mofb_pareto_eum(&v, kF, 3, kW, 3, 2));
  expect_near(v, 7.0 / 3.0, 1e-15);
  expect_ok(mofb_pareto_eum(&v, kR, 3, kW, 3, 2));
  expect_near(v, 8.0 / 3.0, 1e-15);
  expect_ok(mofb_pareto_mul(&v, kF, 3, kR, 3, kW, 3, 2));
  expect_double_eq(v, 1.0);
  expect_ok(mofb_pareto_sparsity(&v, kF, 3, 2));
  expect_double_eq(v, 3.0);
  expect_ok(mofb_pareto_cardinality(&n, kF, 3, 2));
  assert_int_equal(n, 2);
  expect_ok(mofb_pareto_cardinality(&n, kR, 3, 2));
  assert_int_equal(n, 3);
  expect_ok(mofb_pareto_recovered(&n, kF, 3, kR, 3, 2, 0.0));
  assert_int_equal(n, 1);
  expect_ok(mofb_pareto_recovered(&n, kF, 3, kR, 3, 2, 0.5));
  assert_int_equal(n, 1);
  expect_ok(mofb_pareto_recovered(&n, kF, 3, kR, 3, 2, 1.0));
  assert_int_equal(n, 3);
  expect_ok(mofb_pareto_recovered(&n, kF, 3, kR, 3, 2, 1e-4));
  assert_int_equal(n, 1);

  /* The reference against itself. */
  expect_ok(mofb_pareto_igd(&v, kR, 3, kR, 3, 2));
  expect_double_eq(v, 0.0);
  expect_ok(mofb_pareto_igd_plus(&v, kR, 3, kR, 3, 2));
  expect_double_eq(v, 0.0);
  expect_ok(mofb_pareto_mul(&v, kR, 3, kR, 3, kW, 3, 2));
  expect_double_eq(v, 0.0);
  expect_ok(mofb_pareto_recovered(&n, kR, 3, kR, 3, 2, 0.0));
  assert_int_equal(n, 3);

  /* A front dominating the reference: IGD+ 0, IGD the mean distance, MUL negative. */
  {
    const double better[2] = {5, 5};
    expect_ok(mofb_pareto_igd_plus(&v, better, 1, kR, 3, 2));
    expect_double_eq(v, 0.0);
    expect_ok(mofb_pareto_igd(&v, better, 1, kR, 3, 2));
    expect_near(v, (2.0 * sqrt(29.0) + sqrt(18.0)) / 3.0, 1e-14);
    expect_ok(mofb_pareto_mul(&v, better, 1, kR, 3, kW, 3, 2));
    expect_double_eq(v, -2.0); /* best loss is 3 - 5 under both axis weights */
  }

  /* Empty front: IGD and IGD+ are +infinity; recovered counts nothing. */
  v = 0.0;
  expect_ok(mofb_pareto_igd(&v, NULL, 0, kR, 3, 2));
  assert_true(isinf(v) && v > 0);
  v = 0.0;
  expect_ok(mofb_pareto_igd_plus(&v, NULL, 0, kR, 3, 2));
  assert_true(isinf(v) && v > 0);
  expect_ok(mofb_pareto_recovered(&n, NULL, 0, kR, 3, 2, 1.0));
  assert_int_equal(n, 0);
  expect_ok(mofb_pareto_recovered(&n, kF, 3, NULL, 0, 2, 1.0));
  assert_int_equal(n, 0);

  /* Sparsity: fewer than two points give 0; order does not matter. */
  expect_ok(mofb_pareto_sparsity(&v, kF, 1, 2));
  expect_double_eq(v, 0.0);
  expect_ok(mofb_pareto_sparsity(&v, NULL, 0, 2));
  expect_double_eq(v, 0.0);
  {
    const double shuffled[6] = {3, 1, 0, 2, 2, 2};
    expect_ok(mofb_pareto_sparsity(&v, shuffled, 3, 2));
    expect_double_eq(v, 3.0);
  }
  expect_ok(mofb_pareto_cardinality(&n, NULL, 0, 4));
  assert_int_equal(n, 0);

  /* Zero weights are allowed (and -0.0 is not negative). */
  {
    const double zero_w[4] = {0.0, 0.0, -0.0, 1.0};
    expect_ok(mofb_pareto_eum(&v, kF, 3, zero_w, 2, 2));
    expect_double_eq(v, 1.0); /* (0 + 2) / 2 */
  }
}

/* --- Weight generators --------------------------------------------------------------------- */

static double row_sum(const double *row, size_t dim) {
  double s = 0.0;
  size_t i;
  for (i = 0; i < dim; ++i) s += row[i];
  return s;
}

static void test_evenly_spaced(void **state) {
  double out[22];
  size_t i;
  (void)state;
  expect_error(mofb_weights_evenly_spaced(out, 0, 0), MOFB_EINVAL, "num_weights");
  expect_error(mofb_weights_evenly_spaced(out, 2, 1), MOFB_EINVAL, "num_weights must be >= 2");
  expect_error(mofb_weights_evenly_spaced(NULL, 10, 5), MOFB_EINVAL, "out");
  expect_error(mofb_weights_evenly_spaced(out, 9, 5), MOFB_ERANGE, "out_len");
  expect_error(mofb_weights_evenly_spaced(out, 11, 5), MOFB_ERANGE, "out_len is 11, expected 10");
  expect_error(mofb_weights_evenly_spaced(out, 5, 5), MOFB_ERANGE, "out_len");
  expect_error(mofb_weights_evenly_spaced(out, 0, 100000001), MOFB_ERANGE, "num_weights");
  expect_error(mofb_weights_evenly_spaced(out, 0, (size_t)-1), MOFB_ERANGE, "num_weights");

  expect_ok(mofb_weights_evenly_spaced(out, 10, 5));
  {
    static const double expected[10] = {0, 1, 0.25, 0.75, 0.5, 0.5, 0.75, 0.25, 1, 0};
    for (i = 0; i < 10; ++i) expect_double_eq(out[i], expected[i]);
  }
  expect_ok(mofb_weights_evenly_spaced(out, 4, 2));
  expect_double_eq(out[0], 0.0);
  expect_double_eq(out[1], 1.0);
  expect_double_eq(out[2], 1.0);
  expect_double_eq(out[3], 0.0);
  expect_ok(mofb_weights_evenly_spaced(out, 22, 11));
  for (i = 0; i < 11; ++i) {
    expect_near(out[2 * i], (double)i / 10.0, 1e-15);
    assert_true(out[2 * i + 1] >= 0.0);
    expect_double_eq(out[2 * i] + out[2 * i + 1], 1.0);
  }
}

static void test_simplex_lattice_count(void **state) {
  size_t n = 77;
  (void)state;
  expect_error(mofb_weights_simplex_lattice_count(NULL, 3, 4), MOFB_EINVAL, "out");
  expect_error(mofb_weights_simplex_lattice_count(&n, 0, 4), MOFB_EINVAL, "dim");
  assert_int_equal(n, 0);
  expect_error(mofb_weights_simplex_lattice_count(&n, 2, 0), MOFB_EINVAL, "divisions");
  expect_error(mofb_weights_simplex_lattice_count(&n, 60, 60), MOFB_ERANGE, "100000000");
  assert_int_equal(n, 0);
  expect_error(mofb_weights_simplex_lattice_count(&n, 2, UINT32_MAX), MOFB_ERANGE,
               "simplex_lattice");
  expect_error(mofb_weights_simplex_lattice_count(&n, 2, 100000000u), MOFB_ERANGE, "more than");
  expect_error(mofb_weights_simplex_lattice_count(&n, 1000, 1000), MOFB_ERANGE, "more than");

  expect_ok(mofb_weights_simplex_lattice_count(&n, 6, 10));
  assert_int_equal(n, 3003);
  expect_ok(mofb_weights_simplex_lattice_count(&n, 2, 4));
  assert_int_equal(n, 5);
  expect_ok(mofb_weights_simplex_lattice_count(&n, 3, 12));
  assert_int_equal(n, 91);
  expect_ok(mofb_weights_simplex_lattice_count(&n, 1, 0));
  assert_int_equal(n, 1);
  expect_ok(mofb_weights_simplex_lattice_count(&n, 1, 9));
  assert_int_equal(n, 1);
  /* Exactly at the limit of 10^8 points. */
  expect_ok(mofb_weights_simplex_lattice_count(&n, 2, 99999999u));
  assert_int_equal(n, 100000000u);
}

static void test_simplex_lattice(void **state) {
  double small[18];
  double *big;
  size_t i, d;
  (void)state;
  expect_error(mofb_weights_simplex_lattice(small, 18, 0, 2), MOFB_EINVAL, "dim");
  expect_error(mofb_weights_simplex_lattice(small, 18, 3, 0), MOFB_EINVAL, "divisions");
  expect_error(mofb_weights_simplex_lattice(NULL, 18, 3, 2), MOFB_EINVAL, "out");
  expect_error(mofb_weights_simplex_lattice(small, 17, 3, 2), MOFB_ERANGE, "out_len");
  expect_error(mofb_weights_simplex_lattice(small, 19, 3, 2), MOFB_ERANGE, "expected 18");
  expect_error(mofb_weights_simplex_lattice(small, 0, 3, 2), MOFB_ERANGE, "out_len");
  expect_error(mofb_weights_simplex_lattice(small, 18, 60, 60), MOFB_ERANGE, "more than");

  /* (3, 2) in lexicographic order from (0, 0, 2). */
  expect_ok(mofb_weights_simplex_lattice(small, 18, 3, 2));
  {
    static const double expected[18] = {0,   0, 1,   0,   0.5, 0.5, 0, 1, 0,
                                        0.5, 0, 0.5, 0.5, 0.5, 0,   1, 0, 0};
    for (i = 0; i < 18; ++i) expect_double_eq(small[i], expected[i]);
  }
  expect_ok(mofb_weights_simplex_lattice(small, 1, 1, 0));
  expect_double_eq(small[0], 1.0);
  expect_ok(mofb_weights_simplex_lattice(small, 1, 1, 7));
  expect_double_eq(small[0], 1.0);

  /* (6, 10): 3003 rows of k / 10, each summing to exactly 1.0, strictly increasing in
   * lexicographic order of k. */
  big = (double *)malloc(3003 * 6 * sizeof(double));
  assert_non_null(big);
  expect_error(mofb_weights_simplex_lattice(big, 3003 * 6 - 1, 6, 10), MOFB_ERANGE, "out_len");
  expect_ok(mofb_weights_simplex_lattice(big, 3003 * 6, 6, 10));
  {
    long previous = -1;
    for (i = 0; i < 3003; ++i) {
      const double *row = big + 6 * i;
      long code = 0;
      int k_sum = 0;
      for (d = 0; d < 6; ++d) {
        const double k = floor(row[d] * 10.0 + 0.5);
        assert_true(row[d] >= 0.0 && row[d] <= 1.0);
        expect_near(row[d], k / 10.0, 1e-15);
        k_sum += (int)k;
        code = code * 11 + (long)k;
      }
      assert_int_equal(k_sum, 10);
      expect_double_eq(row_sum(row, 6), 1.0);
      assert_true(code > previous);
      previous = code;
    }
    for (d = 0; d < 5; ++d) expect_double_eq(big[d], 0.0);
    expect_double_eq(big[5], 1.0);
    expect_double_eq(big[3002 * 6], 1.0);
    for (d = 1; d < 6; ++d) expect_double_eq(big[3002 * 6 + d], 0.0);
  }
  free(big);

  /* Awkward divisions: rows still sum to exactly 1.0. */
  {
    size_t count = 0;
    double *w;
    expect_ok(mofb_weights_simplex_lattice_count(&count, 4, 7));
    assert_int_equal(count, 120);
    w = (double *)malloc(count * 4 * sizeof(double));
    assert_non_null(w);
    expect_ok(mofb_weights_simplex_lattice(w, count * 4, 4, 7));
    for (i = 0; i < count; ++i) expect_double_eq(row_sum(w + 4 * i, 4), 1.0);
    free(w);
  }
}

static void test_random_weights(void **state) {
  enum { N = 3000, D = 3 };
  double *a = (double *)malloc(N * D * sizeof(double));
  double *b = (double *)malloc(N * D * sizeof(double));
  double mean[D] = {0, 0, 0};
  double one[4];
  size_t i, d;
  (void)state;
  assert_non_null(a);
  assert_non_null(b);
  expect_error(mofb_weights_random(a, 6, 2, 0, 1), MOFB_EINVAL, "dim");
  expect_error(mofb_weights_random(a, 0, 0, 3, 1), MOFB_EINVAL, "num_weights");
  expect_error(mofb_weights_random(a, 0, 100000001, 3, 1), MOFB_ERANGE, "num_weights");
  expect_error(mofb_weights_random(NULL, 6, 2, 3, 1), MOFB_EINVAL, "out");
  expect_error(mofb_weights_random(a, 5, 2, 3, 1), MOFB_ERANGE, "out_len");
  expect_error(mofb_weights_random(a, 7, 2, 3, 1), MOFB_ERANGE, "out_len is 7, expected 6");
  expect_error(mofb_weights_random(a, 6, 100000000, (size_t)-1, 1), MOFB_ERANGE, "out_len");

  expect_ok(mofb_weights_random(a, N * D, N, D, 42));
  expect_ok(mofb_weights_random(b, N * D, N, D, 42));
  assert_memory_equal(a, b, N * D * sizeof(double));
  for (i = 0; i < N; ++i) {
    for (d = 0; d < D; ++d) {
      assert_true(a[i * D + d] >= 0.0 && a[i * D + d] <= 1.0);
      mean[d] += a[i * D + d];
    }
    expect_double_eq(row_sum(a + i * D, D), 1.0);
  }
  /* Dirichlet(1): each coordinate has mean 1/3 (standard error ~0.004 here). */
  for (d = 0; d < D; ++d) expect_near(mean[d] / N, 1.0 / 3.0, 0.02);
  /* Another seed gives other weights. */
  expect_ok(mofb_weights_random(b, N * D, N, D, 43));
  assert_memory_not_equal(a, b, N * D * sizeof(double));
  expect_ok(mofb_weights_random(b, N * D, N, D, 0));
  assert_memory_not_equal(a, b, N * D * sizeof(double));
  /* Rows are not all the same. */
  assert_memory_not_equal(a, a + D, D * sizeof(double));
  /* "The same seed gives the same weights on every platform": values recorded for seed 42,
   * 2 weights of dim 3, as exact hexadecimal doubles. The generator uses only uniform draws,
   * sorting and subtraction, so these hold on any IEEE-754 platform. */
  {
    static const double golden[6] = {0x1.a27b96dbda8fcp-2, 0x1.69a82fbf6724cp-3,
                                     0x1.a8b0514471ddep-2, 0x1.ed88f49e2677p-3,
                                     0x1.7aa707546e84p-3,  0x1.25f401035ac14p-1};
    double w[6];
    expect_ok(mofb_weights_random(w, 6, 2, 3, 42));
    for (i = 0; i < 6; ++i) expect_double_eq(w[i], golden[i]);
    /* The first 2 of 3000 weights are the same 2 weights. */
    assert_memory_equal(w, a, sizeof w);
  }
  /* One objective: every weight is exactly 1. */
  expect_ok(mofb_weights_random(one, 4, 4, 1, 9));
  for (i = 0; i < 4; ++i) expect_double_eq(one[i], 1.0);
  free(a);
  free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_filter_errors),
      cmocka_unit_test(test_filter_values),
      cmocka_unit_test(test_filter_brute_force),
      cmocka_unit_test(test_hypervolume_errors),
      cmocka_unit_test(test_hypervolume_values),
      cmocka_unit_test(test_hypervolume_brute_force),
      cmocka_unit_test(test_distance_indicator_errors),
      cmocka_unit_test(test_utility_indicator_errors),
      cmocka_unit_test(test_set_indicator_errors),
      cmocka_unit_test(test_indicator_values),
      cmocka_unit_test(test_evenly_spaced),
      cmocka_unit_test(test_simplex_lattice_count),
      cmocka_unit_test(test_simplex_lattice),
      cmocka_unit_test(test_random_weights),
  };
  return cmocka_run_group_tests(tests, NULL, expect_report_teardown);
}
