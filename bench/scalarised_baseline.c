/* The cost of the alternative to zero-shot extraction: training one scalarised policy per
 * weight. Tabular Q-learning on Deep Sea Treasure, for each of N evenly spaced weights w, on
 * the scalar reward w . r (undiscounted, as the recovery is measured), until the greedy policy
 * earns the optimal scalarised return max over the reference front of w . R (checked every
 * `check_every` steps), or a per-weight cap. Prints the env steps and the wall time per weight
 * and in total, and how many distinct Pareto points the N policies found.
 *
 * Q-learning with optimistic initial values (every Q starts at the best achievable scalar
 * value, so unvisited actions look promising and exploration is systematic), step size 0.5,
 * epsilon-greedy 0.1. It is a simple, strong baseline for a 121-cell deterministic grid; a DQN
 * would need more steps, not fewer.
 *
 * Usage: mofb_bench_scalarised_baseline [env-id] [num_weights] [cap_steps_per_weight] [seed]
 * A client of the public C API. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mofb.h>

#define CHECK(call)                                          \
  do {                                                       \
    if ((call) != MOFB_OK) {                                 \
      fprintf(stderr, "%s: %s\n", #call, mofb_last_error()); \
      exit(1);                                               \
    }                                                        \
  } while (0)

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* xorshift64*: the baseline's own randomness. */
static uint64_t g_rng = 88172645463325252ull;
static double uniform(void) {
  g_rng ^= g_rng >> 12;
  g_rng ^= g_rng << 25;
  g_rng ^= g_rng >> 27;
  return (double)((g_rng * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}

enum { ACTIONS = 4 };

typedef struct {
  int rows, cols;
  double *q; /* rows * cols * ACTIONS */
} Table;

static double *q_at(Table *t, const double *obs) {
  return t->q + (((size_t)obs[0] * (size_t)t->cols + (size_t)obs[1]) * ACTIONS);
}

static int greedy(const double *q) {
  int best = 0, a;
  for (a = 1; a < ACTIONS; ++a) {
    if (q[a] > q[best]) best = a;
  }
  return best;
}

/* The greedy policy's undiscounted vector return from the start (no learning). */
static void greedy_return(Table *t, mofb_env *env, double *ret) {
  double obs[2], r[2];
  int32_t term = 0, trunc = 0;
  ret[0] = ret[1] = 0;
  CHECK(mofb_env_reset(obs, 2, env, 0));
  while (!term && !trunc) {
    CHECK(mofb_env_step(obs, 2, r, 2, &term, &trunc, env, greedy(q_at(t, obs))));
    ret[0] += r[0];
    ret[1] += r[1];
  }
}

int main(int argc, char **argv) {
  const char *id = argc > 1 ? argv[1] : "dst-convex";
  const int num_weights = argc > 2 ? atoi(argv[2]) : 121;
  const long cap = argc > 3 ? atol(argv[3]) : 200000;
  const long check_every = 500;
  const double alpha = 0.5, epsilon = 0.1;
  mofb_env *env = NULL, *eval_env = NULL; /* eval_env checks the greedy policy mid-episode */
  double *weights, *front, high[2], low[2];
  size_t num_points = 0;
  Table t;
  long total_steps = 0;
  int converged = 0, i, distinct = 0;
  double start, found[256][2];
  if (argc > 4) g_rng += (uint64_t)atoll(argv[4]);
  CHECK(mofb_env_create(&env, id, NULL));
  CHECK(mofb_env_clone(&eval_env, env));
  CHECK(mofb_env_obs_bounds(low, high, 2, env));
  t.rows = (int)high[0] + 1;
  t.cols = (int)high[1] + 1;
  t.q = malloc(sizeof(double) * (size_t)t.rows * (size_t)t.cols * ACTIONS);
  weights = malloc(sizeof(double) * 2 * (size_t)num_weights);
  CHECK(mofb_weights_evenly_spaced(weights, 2 * (size_t)num_weights, (size_t)num_weights));
  CHECK(mofb_env_reference_front(NULL, 0, &num_points, env, 1.0, NULL, 0, MOFB_FRONT_NONDOMINATED));
  front = malloc(sizeof(double) * 2 * num_points);
  CHECK(mofb_env_reference_front(front, 2 * num_points, &num_points, env, 1.0, NULL, 0,
                                 MOFB_FRONT_NONDOMINATED));
  start = now();
  for (i = 0; i < num_weights; ++i) {
    const double *w = weights + 2 * i;
    double best = -INFINITY, optimistic = 0, ret[2];
    long steps = 0;
    size_t k, n = (size_t)t.rows * (size_t)t.cols * ACTIONS;
    int done = 0, p;
    for (k = 0; k < num_points; ++k) {
      const double v = w[0] * front[2 * k] + w[1] * front[2 * k + 1];
      if (v > best) best = v;
      if (w[0] * front[2 * k] > optimistic) optimistic = w[0] * front[2 * k];
    }
    for (k = 0; k < n; ++k) t.q[k] = optimistic;
    while (!done && steps < cap) {
      double obs[2], next[2], r[2];
      int32_t term = 0, trunc = 0;
      CHECK(mofb_env_reset(obs, 2, env, 0));
      while (!term && !trunc && steps < cap) {
        double *q = q_at(&t, obs);
        const int a = uniform() < epsilon ? (int)(uniform() * ACTIONS) : greedy(q);
        double target;
        CHECK(mofb_env_step(next, 2, r, 2, &term, &trunc, env, a));
        target = w[0] * r[0] + w[1] * r[1];
        if (!term) {
          const double *qn = q_at(&t, next);
          target += qn[greedy(qn)];
        }
        q[a] += alpha * (target - q[a]);
        memcpy(obs, next, sizeof obs);
        ++steps;
        if (steps % check_every == 0) {
          greedy_return(&t, eval_env, ret);
          if (w[0] * ret[0] + w[1] * ret[1] >= best - 1e-9) done = 1;
        }
      }
    }
    greedy_return(&t, eval_env, ret);
    converged += done;
    total_steps += steps;
    for (p = 0; p < distinct; ++p) {
      if (fabs(found[p][0] - ret[0]) < 1e-9 && fabs(found[p][1] - ret[1]) < 1e-9) break;
    }
    if (p == distinct && distinct < 256) {
      found[distinct][0] = ret[0];
      found[distinct][1] = ret[1];
      ++distinct;
    }
  }
  {
    const double seconds = now() - start;
    size_t k;
    int recovered = 0, p;
    for (k = 0; k < num_points; ++k) {
      for (p = 0; p < distinct; ++p) {
        if (fabs(found[p][0] - front[2 * k]) <= 1e-4 &&
            fabs(found[p][1] - front[2 * k + 1]) <= 1e-4) {
          ++recovered;
          break;
        }
      }
    }
    printf(
        "%s: %d weights, tabular Q-learning per weight (optimistic init, alpha %.2g, epsilon "
        "%.2g)\n",
        id, num_weights, alpha, epsilon);
    printf("converged to the optimal scalarised return: %d/%d weights (cap %ld steps each)\n",
           converged, num_weights, cap);
    printf("env steps: %ld in total, %.0f per weight; wall time %.2f s\n", total_steps,
           (double)total_steps / num_weights, seconds);
    printf("Pareto points found by the %d policies: %d/%zu\n", num_weights, recovered, num_points);
    printf("RESULT env=%s weights=%d env_steps=%ld seconds=%.3f converged=%d recovered=%d of=%zu\n",
           id, num_weights, total_steps, seconds, converged, recovered, num_points);
  }
  free(front);
  free(weights);
  free(t.q);
  mofb_env_destroy(eval_env);
  mofb_env_destroy(env);
  return 0;
}
