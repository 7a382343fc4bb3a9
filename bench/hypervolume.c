/*
 * Hypervolume speed: mutually non-dominated points on the positive unit sphere (random
 * Dirichlet directions, normalised), reference point at the origin, for 2 to 6 objectives.
 * Prints the median time of one call over repeated runs.
 *
 * Usage: mofb_bench_hypervolume [max_points]   (default 128)
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <mofb.h>

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int compare_doubles(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  const size_t max_points = argc > 1 ? (size_t)strtoul(argv[1], NULL, 10) : 128;
  const size_t sizes[] = {16, 32, 64, 128, 256};
  size_t dim, s;
  printf("libmofb %s hypervolume (WFG), points on the unit sphere, ref = origin\n",
         mofb_version_string());
  printf("%4s %7s %14s %14s\n", "dim", "points", "median ms", "hypervolume");
  for (dim = 2; dim <= 6; ++dim) {
    for (s = 0; s < sizeof sizes / sizeof sizes[0] && sizes[s] <= max_points; ++s) {
      const size_t n = sizes[s];
      double *points = malloc(n * dim * sizeof *points);
      double ref[6] = {0, 0, 0, 0, 0, 0};
      double times[15], hv = 0.0;
      size_t i, j, r;
      if (points == NULL) return 1;
      if (mofb_weights_random(points, n * dim, n, dim, 1234 + dim) != MOFB_OK) return 1;
      for (i = 0; i < n; ++i) {
        double norm = 0.0;
        for (j = 0; j < dim; ++j) norm += points[i * dim + j] * points[i * dim + j];
        for (j = 0; j < dim; ++j) points[i * dim + j] /= sqrt(norm);
      }
      for (r = 0; r < 15; ++r) {
        const double start = now_seconds();
        if (mofb_pareto_hypervolume(&hv, points, n, dim, ref, dim) != MOFB_OK) {
          fprintf(stderr, "%s\n", mofb_last_error());
          return 1;
        }
        times[r] = now_seconds() - start;
      }
      qsort(times, 15, sizeof times[0], compare_doubles);
      printf("%4zu %7zu %14.3f %14.6f\n", dim, n, 1e3 * times[7], hv);
      free(points);
    }
  }
  return 0;
}
