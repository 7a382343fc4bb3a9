/* Misuse of pareto.h: the indicators and the weight generators. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <mofb.h>

#include "misuse/misuse.h"

#define HUGE_LEN ((size_t)-1)

/* Two-objective sets: a front, a reference, weights, and sets carrying NaN / infinity. */
static const double front[] = {1.0, 2.0, 2.0, 1.0};
static const double reference[] = {1.0, 3.0, 3.0, 1.0};
static const double weights[] = {0.5, 0.5, 1.0, 0.0};
static const double negative_weights[] = {0.5, 0.5, -1.0, 2.0};
static const double with_nan[] = {1.0, 2.0, NAN, 1.0};
static const double with_inf[] = {1.0, INFINITY, 2.0, 1.0};
static const double with_minus_inf[] = {-INFINITY, 2.0, 2.0, 1.0};
static const double ref_point[] = {0.0, 0.0};
static const double ref_nan[] = {0.0, NAN};

static void filter(void **state) {
  double out[4];
  size_t num = 99;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_pareto_filter(out, 4, NULL, front, 2, 2), MOFB_EINVAL,
         "num_out is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_filter(out, 4, &num, NULL, 2, 2), MOFB_EINVAL, "points is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_filter(NULL, 4, &num, front, 2, 2), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_LENGTH, mofb_pareto_filter(out, 3, &num, front, 2, 2), MOFB_ERANGE,
         "out_len is 3, need 4");
  assert_int_equal(num, 2); /* the count is reported even so */
  MISUSE(MISUSE_LENGTH, mofb_pareto_filter(out, 4, &num, front, 2, 0), MOFB_EINVAL,
         "dim must be >= 1");
  MISUSE(MISUSE_LENGTH, mofb_pareto_filter(out, 4, &num, front, HUGE_LEN, 2), MOFB_ERANGE,
         "overflows");
  MISUSE(MISUSE_NUMBER, mofb_pareto_filter(out, 4, &num, with_nan, 2, 2), MOFB_EINVAL,
         "points[2] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_pareto_filter(out, 4, &num, with_inf, 2, 2), MOFB_EINVAL,
         "points[1] is not finite");
}

static void hypervolume(void **state) {
  double hv = -1.0;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_pareto_hypervolume(NULL, front, 2, 2, ref_point, 2), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_hypervolume(&hv, NULL, 2, 2, ref_point, 2), MOFB_EINVAL,
         "points is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_hypervolume(&hv, front, 2, 2, NULL, 2), MOFB_EINVAL,
         "ref is NULL");
  MISUSE(MISUSE_LENGTH, mofb_pareto_hypervolume(&hv, front, 2, 2, ref_point, 1), MOFB_ERANGE,
         "ref_len is 1");
  MISUSE(MISUSE_LENGTH, mofb_pareto_hypervolume(&hv, front, 2, 2, ref_point, 0), MOFB_ERANGE,
         "ref_len is 0");
  MISUSE(MISUSE_LENGTH, mofb_pareto_hypervolume(&hv, front, 2, 0, ref_point, 0), MOFB_EINVAL,
         "dim");
  MISUSE(MISUSE_LENGTH, mofb_pareto_hypervolume(&hv, front, HUGE_LEN / 2, 4, ref_point, 4),
         MOFB_ERANGE, "overflows");
  MISUSE(MISUSE_NUMBER, mofb_pareto_hypervolume(&hv, with_nan, 2, 2, ref_point, 2), MOFB_EINVAL,
         "points[2] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_pareto_hypervolume(&hv, with_minus_inf, 2, 2, ref_point, 2),
         MOFB_EINVAL, "points[0] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_pareto_hypervolume(&hv, front, 2, 2, ref_nan, 2), MOFB_EINVAL,
         "ref[1] is not finite");
  assert_true(hv == -1.0); /* no failure wrote the output */
}

static void distances(void **state) {
  double d;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_pareto_igd(NULL, front, 2, reference, 2, 2), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_igd(&d, NULL, 2, reference, 2, 2), MOFB_EINVAL, "front is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_igd(&d, front, 2, NULL, 2, 2), MOFB_EINVAL, "reference is NULL");
  MISUSE(MISUSE_LENGTH, mofb_pareto_igd(&d, front, 2, reference, 0, 2), MOFB_ERANGE,
         "reference is empty");
  MISUSE(MISUSE_LENGTH, mofb_pareto_igd(&d, front, 2, reference, 2, 0), MOFB_EINVAL, "dim");
  MISUSE(MISUSE_LENGTH, mofb_pareto_igd(&d, front, HUGE_LEN, reference, 2, 2), MOFB_ERANGE,
         "front overflows");
  MISUSE(MISUSE_NUMBER, mofb_pareto_igd(&d, with_nan, 2, reference, 2, 2), MOFB_EINVAL,
         "front[2] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_pareto_igd(&d, front, 2, with_inf, 2, 2), MOFB_EINVAL,
         "reference[1] is not finite");

  MISUSE(MISUSE_NULL, mofb_pareto_igd_plus(NULL, front, 2, reference, 2, 2), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_igd_plus(&d, NULL, 2, reference, 2, 2), MOFB_EINVAL,
         "front is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_igd_plus(&d, front, 2, NULL, 2, 2), MOFB_EINVAL,
         "reference is NULL");
  MISUSE(MISUSE_LENGTH, mofb_pareto_igd_plus(&d, front, 2, reference, 0, 2), MOFB_ERANGE,
         "reference is empty");
  MISUSE(MISUSE_LENGTH, mofb_pareto_igd_plus(&d, front, 2, reference, HUGE_LEN, 2), MOFB_ERANGE,
         "reference overflows");
  MISUSE(MISUSE_NUMBER, mofb_pareto_igd_plus(&d, with_minus_inf, 2, reference, 2, 2), MOFB_EINVAL,
         "front[0] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_pareto_igd_plus(&d, front, 2, with_nan, 2, 2), MOFB_EINVAL,
         "reference[2] is not finite");
}

static void utilities(void **state) {
  double u;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_pareto_eum(NULL, front, 2, weights, 2, 2), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_eum(&u, NULL, 2, weights, 2, 2), MOFB_EINVAL, "front is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_eum(&u, front, 2, NULL, 2, 2), MOFB_EINVAL, "weights is NULL");
  MISUSE(MISUSE_LENGTH, mofb_pareto_eum(&u, front, 0, weights, 2, 2), MOFB_ERANGE,
         "front is empty");
  MISUSE(MISUSE_LENGTH, mofb_pareto_eum(&u, front, 2, weights, 0, 2), MOFB_ERANGE,
         "weights is empty");
  MISUSE(MISUSE_LENGTH, mofb_pareto_eum(&u, front, 2, weights, HUGE_LEN, 2), MOFB_ERANGE,
         "weights overflows");
  MISUSE(MISUSE_NUMBER, mofb_pareto_eum(&u, front, 2, negative_weights, 2, 2), MOFB_EINVAL,
         "negative");
  MISUSE(MISUSE_NUMBER, mofb_pareto_eum(&u, with_inf, 2, weights, 2, 2), MOFB_EINVAL,
         "front[1] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_pareto_eum(&u, front, 2, with_nan, 2, 2), MOFB_EINVAL,
         "weights[2] is not finite");

  MISUSE(MISUSE_NULL, mofb_pareto_mul(NULL, front, 2, reference, 2, weights, 2, 2), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_mul(&u, NULL, 2, reference, 2, weights, 2, 2), MOFB_EINVAL,
         "front is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_mul(&u, front, 2, NULL, 2, weights, 2, 2), MOFB_EINVAL,
         "reference is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_mul(&u, front, 2, reference, 2, NULL, 2, 2), MOFB_EINVAL,
         "weights is NULL");
  MISUSE(MISUSE_LENGTH, mofb_pareto_mul(&u, front, 2, reference, 0, weights, 2, 2), MOFB_ERANGE,
         "reference is empty");
  MISUSE(MISUSE_LENGTH, mofb_pareto_mul(&u, front, 2, reference, 2, weights, 2, 0), MOFB_EINVAL,
         "dim");
  MISUSE(MISUSE_NUMBER, mofb_pareto_mul(&u, front, 2, reference, 2, negative_weights, 2, 2),
         MOFB_EINVAL, "negative");
  MISUSE(MISUSE_NUMBER, mofb_pareto_mul(&u, front, 2, with_nan, 2, weights, 2, 2), MOFB_EINVAL,
         "reference[2] is not finite");
}

static void counts_and_spread(void **state) {
  double s;
  size_t n = 77;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_pareto_sparsity(NULL, front, 2, 2), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_sparsity(&s, NULL, 2, 2), MOFB_EINVAL, "points is NULL");
  MISUSE(MISUSE_LENGTH, mofb_pareto_sparsity(&s, front, 2, 0), MOFB_EINVAL, "dim");
  MISUSE(MISUSE_NUMBER, mofb_pareto_sparsity(&s, with_inf, 2, 2), MOFB_EINVAL,
         "points[1] is not finite");

  MISUSE(MISUSE_NULL, mofb_pareto_cardinality(NULL, front, 2, 2), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_cardinality(&n, NULL, 2, 2), MOFB_EINVAL, "points is NULL");
  MISUSE(MISUSE_LENGTH, mofb_pareto_cardinality(&n, front, HUGE_LEN, 2), MOFB_ERANGE, "overflows");
  MISUSE(MISUSE_NUMBER, mofb_pareto_cardinality(&n, with_nan, 2, 2), MOFB_EINVAL,
         "points[2] is not finite");

  MISUSE(MISUSE_NULL, mofb_pareto_recovered(NULL, front, 2, reference, 2, 2, 1e-4), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_recovered(&n, NULL, 2, reference, 2, 2, 1e-4), MOFB_EINVAL,
         "front is NULL");
  MISUSE(MISUSE_NULL, mofb_pareto_recovered(&n, front, 2, NULL, 2, 2, 1e-4), MOFB_EINVAL,
         "reference is NULL");
  MISUSE(MISUSE_LENGTH, mofb_pareto_recovered(&n, front, 2, reference, 2, 0, 1e-4), MOFB_EINVAL,
         "dim");
  MISUSE(MISUSE_NUMBER, mofb_pareto_recovered(&n, front, 2, reference, 2, 2, -1e-4), MOFB_EINVAL,
         "tolerance");
  MISUSE(MISUSE_NUMBER, mofb_pareto_recovered(&n, front, 2, reference, 2, 2, NAN), MOFB_EINVAL,
         "tolerance");
  MISUSE(MISUSE_NUMBER, mofb_pareto_recovered(&n, front, 2, reference, 2, 2, INFINITY), MOFB_EINVAL,
         "tolerance");
  MISUSE(MISUSE_NUMBER, mofb_pareto_recovered(&n, with_nan, 2, reference, 2, 2, 1e-4), MOFB_EINVAL,
         "front[2] is not finite");
}

static void weight_generators(void **state) {
  double out[8];
  size_t count = 5;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_weights_evenly_spaced(NULL, 6, 3), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_LENGTH, mofb_weights_evenly_spaced(out, 5, 3), MOFB_ERANGE, "out_len is 5");
  MISUSE(MISUSE_LENGTH, mofb_weights_evenly_spaced(out, 0, 3), MOFB_ERANGE, "out_len is 0");
  MISUSE(MISUSE_LENGTH, mofb_weights_evenly_spaced(out, 2, 1), MOFB_EINVAL,
         "num_weights must be >= 2");
  MISUSE(MISUSE_LENGTH, mofb_weights_evenly_spaced(out, 0, 0), MOFB_EINVAL,
         "num_weights must be >= 2");
  MISUSE(MISUSE_LENGTH, mofb_weights_evenly_spaced(out, 8, HUGE_LEN), MOFB_ERANGE,
         "num_weights exceeds");

  MISUSE(MISUSE_NULL, mofb_weights_simplex_lattice_count(NULL, 3, 4), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_LENGTH, mofb_weights_simplex_lattice_count(&count, 0, 4), MOFB_EINVAL,
         "dim must be >= 1");
  MISUSE(MISUSE_NUMBER, mofb_weights_simplex_lattice_count(&count, 3, 0), MOFB_EINVAL,
         "divisions must be >= 1");
  MISUSE(MISUSE_NUMBER, mofb_weights_simplex_lattice_count(&count, 50, 0xFFFFFFFFu), MOFB_ERANGE,
         "more than 100000000 weights");
  MISUSE(MISUSE_LENGTH, mofb_weights_simplex_lattice_count(&count, HUGE_LEN, 2), MOFB_ERANGE,
         "more than 100000000 weights");

  MISUSE(MISUSE_NULL, mofb_weights_simplex_lattice(NULL, 6, 2, 2), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_LENGTH, mofb_weights_simplex_lattice(out, 5, 2, 2), MOFB_ERANGE, "out_len is 5");
  MISUSE(MISUSE_LENGTH, mofb_weights_simplex_lattice(out, 6, 0, 2), MOFB_EINVAL,
         "dim must be >= 1");
  MISUSE(MISUSE_NUMBER, mofb_weights_simplex_lattice(out, 6, 2, 0), MOFB_EINVAL,
         "divisions must be >= 1");
  MISUSE(MISUSE_NUMBER, mofb_weights_simplex_lattice(out, 8, 40, 1000000u), MOFB_ERANGE,
         "more than 100000000 weights");

  MISUSE(MISUSE_NULL, mofb_weights_random(NULL, 8, 4, 2, 0), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_LENGTH, mofb_weights_random(out, 7, 4, 2, 0), MOFB_ERANGE, "out_len is 7");
  MISUSE(MISUSE_LENGTH, mofb_weights_random(out, 8, 0, 2, 0), MOFB_EINVAL,
         "num_weights must be >= 1");
  MISUSE(MISUSE_LENGTH, mofb_weights_random(out, 8, 4, 0, 0), MOFB_EINVAL, "dim must be >= 1");
  MISUSE(MISUSE_LENGTH, mofb_weights_random(out, 8, HUGE_LEN, 2, 0), MOFB_ERANGE,
         "num_weights exceeds");
  MISUSE(MISUSE_LENGTH, mofb_weights_random(out, 8, 4, HUGE_LEN, 0), MOFB_ERANGE, "out_len");
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(filter),
    cmocka_unit_test(hypervolume),
    cmocka_unit_test(distances),
    cmocka_unit_test(utilities),
    cmocka_unit_test(counts_and_spread),
    cmocka_unit_test(weight_generators),
};

const struct misuse_group misuse_pareto_group = {"misuse: Pareto toolkit", tests,
                                                 MISUSE_ARRAY_LEN(tests), NULL, NULL};
