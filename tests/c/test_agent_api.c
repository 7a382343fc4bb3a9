/* The Forward-Backward agent API (agent.h): versioned structs, creation, hyperparameters,
 * online and offline training with progress callbacks, queries, reward inference and
 * checkpoints. Agents are tiny (z_dim 8, 32 hidden units, batches of 16) so that the whole
 * file runs in seconds, and in a few minutes under valgrind. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dirent.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <cmocka.h>

#include <mofb.h>

#include "expect.h"

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

/* Non-NULL pointers that a failing call must overwrite with NULL. */
#define SENTINEL_AGENT ((mofb_agent *)(uintptr_t)0x1)

enum { Z_DIM = 8, HIDDEN = 16, DST_CELLS = 121, NUM_LATENTS = 4 };

/* The temporary directory of this run (created by the group setup). */
static char g_tmpdir[64];

static void path_in_tmp(char *out, size_t size, const char *name) {
  int n = snprintf(out, size, "%s/%s", g_tmpdir, name);
  assert_true(n > 0 && (size_t)n < size);
}

/* --- Small helpers ----------------------------------------------------------------------- */

static mofb_env *make_env(const char *id) {
  mofb_env *env = NULL;
  expect_ok(mofb_env_create(&env, id, NULL));
  assert_non_null(env);
  return env;
}

static mofb_agent_options small_options(int32_t encoding, uint64_t seed) {
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  opts.encoding = encoding;
  opts.z_dim = Z_DIM;
  opts.f_hidden = HIDDEN;
  opts.b_hidden = HIDDEN;
  opts.seed = seed;
  return opts;
}

static void set_small_params(mofb_agent *agent) {
  expect_ok(mofb_agent_set_param(agent, "batch_size", 16));
  expect_ok(mofb_agent_set_param(agent, "random_steps", 100));
}

static mofb_agent *make_agent(const mofb_env *env, int32_t encoding, uint64_t seed) {
  mofb_agent_options opts = small_options(encoding, seed);
  mofb_agent *agent = SENTINEL_AGENT;
  expect_ok(mofb_agent_create(&agent, env, &opts));
  assert_non_null(agent);
  assert_true(agent != SENTINEL_AGENT);
  set_small_params(agent);
  return agent;
}

/* A one-hot DST agent trained online for `steps` steps on its own dst-convex environment. */
static mofb_agent *make_trained_dst_agent(uint64_t seed, uint64_t steps) {
  mofb_env *env = make_env("dst-convex");
  mofb_agent *agent = make_agent(env, MOFB_ENCODING_ONE_HOT, seed);
  expect_ok(mofb_agent_train(agent, env, steps, 0, NULL, NULL));
  mofb_env_destroy(env);
  return agent;
}

static mofb_agent *make_spaces_agent(uint32_t obs_dim, uint32_t num_actions, const double *low,
                                     const double *high, size_t bounds_len, int32_t encoding,
                                     uint64_t seed) {
  mofb_agent_options opts = small_options(encoding, seed);
  mofb_agent *agent = SENTINEL_AGENT;
  expect_ok(
      mofb_agent_create_for_spaces(&agent, obs_dim, num_actions, low, high, bounds_len, &opts));
  assert_non_null(agent);
  assert_true(agent != SENTINEL_AGENT);
  set_small_params(agent);
  return agent;
}

/* A one-hot agent with DST's spaces (a 11 x 11 grid, 4 actions) and no environment. */
static mofb_agent *make_dst_spaces_agent(uint64_t seed) {
  static const double low[2] = {0, 0}, high[2] = {10, 10};
  return make_spaces_agent(2, 4, low, high, 2, MOFB_ENCODING_ONE_HOT, seed);
}

static mofb_agent_info info_of(const mofb_agent *agent) {
  mofb_agent_info info = MOFB_AGENT_INFO_INIT;
  expect_ok(mofb_agent_get_info(&info, agent));
  return info;
}

static uint64_t transitions_of(const mofb_agent *agent) { return info_of(agent).transitions; }

/* Every cell of the 11 x 11 DST grid, row by row. */
static void dst_cells(double *obs) {
  int r, c;
  for (r = 0; r <= 10; ++r) {
    for (c = 0; c <= 10; ++c) {
      obs[2 * (11 * r + c)] = r;
      obs[2 * (11 * r + c) + 1] = c;
    }
  }
}

/* A deterministic pseudo-random sequence (a 64-bit LCG) for the tests' own choices. */
static uint64_t lcg_next(uint64_t *state) {
  *state = *state * 6364136223846793005ull + 1442695040888963407ull;
  return *state >> 33;
}

/* NUM_LATENTS latents of norm sqrt(Z_DIM): pseudo-random, then axis-aligned. */
static void make_latents(double *z) {
  uint64_t s = 12345;
  int i, c;
  for (i = 0; i < NUM_LATENTS; ++i) {
    double norm = 0.0;
    for (c = 0; c < Z_DIM; ++c) {
      double v = (double)(lcg_next(&s) % 2001) / 1000.0 - 1.0;
      if (i == NUM_LATENTS - 1) v = c == 0 ? 1.0 : 0.0;
      z[i * Z_DIM + c] = v;
      norm += v * v;
    }
    for (c = 0; c < Z_DIM; ++c) z[i * Z_DIM + c] *= sqrt((double)Z_DIM) / sqrt(norm);
  }
}

static double norm_of(const double *v, size_t n) {
  double sum = 0.0;
  size_t i;
  for (i = 0; i < n; ++i) sum += v[i] * v[i];
  return sqrt(sum);
}

/* The answers of an agent to a fixed set of queries over the DST grid. */
typedef struct {
  int32_t actions[NUM_LATENTS][DST_CELLS];
  double q[NUM_LATENTS][DST_CELLS * 4];
  double embedded[DST_CELLS * Z_DIM];
} DstAnswers;

static void dst_answers(DstAnswers *out, const mofb_agent *agent) {
  double obs[2 * DST_CELLS], z[NUM_LATENTS * Z_DIM], zs[DST_CELLS * Z_DIM];
  int i, k, c;
  memset(out, 0, sizeof *out);
  dst_cells(obs);
  make_latents(z);
  for (i = 0; i < NUM_LATENTS; ++i) {
    for (k = 0; k < DST_CELLS; ++k) {
      for (c = 0; c < Z_DIM; ++c) zs[k * Z_DIM + c] = z[i * Z_DIM + c];
    }
    expect_ok(
        mofb_agent_act(out->actions[i], DST_CELLS, agent, obs, ARRAY_LEN(obs), zs, ARRAY_LEN(zs)));
    expect_ok(mofb_agent_q_values(out->q[i], ARRAY_LEN(out->q[i]), agent, obs, ARRAY_LEN(obs), zs,
                                  ARRAY_LEN(zs), DST_CELLS));
  }
  expect_ok(mofb_agent_embed(out->embedded, ARRAY_LEN(out->embedded), agent, obs, ARRAY_LEN(obs),
                             DST_CELLS));
}

/* --- Files ------------------------------------------------------------------------------- */

static void write_bytes(const char *path, const void *data, size_t size) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  if (size != 0) assert_int_equal(fwrite(data, 1, size, f), size);
  assert_int_equal(fclose(f), 0);
}

/* The whole file (malloc'ed; the caller frees it). */
static unsigned char *read_bytes(const char *path, size_t *size) {
  FILE *f = fopen(path, "rb");
  unsigned char *data;
  long length;
  assert_non_null(f);
  assert_int_equal(fseek(f, 0, SEEK_END), 0);
  length = ftell(f);
  assert_true(length >= 0);
  assert_int_equal(fseek(f, 0, SEEK_SET), 0);
  data = (unsigned char *)malloc((size_t)length + 1);
  assert_non_null(data);
  assert_int_equal(fread(data, 1, (size_t)length, f), (size_t)length);
  fclose(f);
  *size = (size_t)length;
  return data;
}

/* Number of entries of the temporary directory whose name contains `needle`. */
static int count_entries_containing(const char *needle) {
  DIR *dir = opendir(g_tmpdir);
  struct dirent *entry;
  int count = 0;
  assert_non_null(dir);
  while ((entry = readdir(dir)) != NULL) {
    if (strstr(entry->d_name, needle) != NULL) ++count;
  }
  closedir(dir);
  return count;
}

static void remove_tree(const char *path) {
  DIR *dir = opendir(path);
  struct dirent *entry;
  if (dir == NULL) {
    unlink(path);
    return;
  }
  while ((entry = readdir(dir)) != NULL) {
    char child[512];
    struct stat info;
    if (strcmp(entry->d_name, ".") == 0 || strcmp(entry->d_name, "..") == 0) continue;
    snprintf(child, sizeof child, "%s/%s", path, entry->d_name);
    if (lstat(child, &info) == 0 && S_ISDIR(info.st_mode)) {
      remove_tree(child);
    } else {
      unlink(child);
    }
  }
  closedir(dir);
  rmdir(path);
}

static int group_setup(void **state) {
  (void)state;
  strcpy(g_tmpdir, "/tmp/mofb-agent-test-XXXXXX");
  if (mkdtemp(g_tmpdir) == NULL) {
    perror("mkdtemp");
    return -1;
  }
  return 0;
}

static int group_teardown(void **state) {
  remove_tree(g_tmpdir);
  return expect_report_teardown(state);
}

/* --- A user-defined environment (unbounded observations) --------------------------------- */

typedef struct {
  int t;
} Walk;

/* obs = (t, -t), 4 actions, reward (1, action); the episode terminates at t = 5. */
static int walk_reset(void *user_data, uint64_t seed, double *obs, size_t obs_len) {
  Walk *w = (Walk *)user_data;
  size_t i;
  (void)seed;
  w->t = 0;
  for (i = 0; i < obs_len; ++i) obs[i] = 0.0;
  return 0;
}

static int walk_step(void *user_data, int32_t action, double *obs, size_t obs_len, double *reward,
                     size_t reward_len, int32_t *terminated, int32_t *truncated) {
  Walk *w = (Walk *)user_data;
  size_t i;
  (void)truncated;
  w->t++;
  for (i = 0; i < obs_len; ++i) obs[i] = (i % 2 == 0) ? w->t : -w->t;
  for (i = 0; i < reward_len; ++i) reward[i] = i == 0 ? 1.0 : (double)action;
  *terminated = w->t >= 5;
  return 0;
}

static mofb_env *make_walk_env(Walk *walk, uint32_t obs_dim) {
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks cb = MOFB_ENV_CALLBACKS_INIT;
  mofb_env *env = NULL;
  spec.obs_dim = obs_dim;
  spec.num_actions = 4;
  spec.reward_dim = 2;
  cb.reset = walk_reset;
  cb.step = walk_step;
  expect_ok(mofb_env_create_custom(&env, &spec, &cb, walk));
  assert_non_null(env);
  return env;
}

/* --- Progress callbacks ------------------------------------------------------------------ */

typedef struct {
  int calls;
  int stop_at_call;    /* return non-zero at this call (1-based); 0 = never */
  uint64_t total;      /* expected progress->total */
  uint64_t base_steps; /* env_steps before the call (online: done == env_steps - base) */
  int online;
  uint64_t last_done, last_env_steps, last_updates, last_episodes;
  double last_elapsed;
  int ok; /* every check below held */
} Recorder;

static Recorder recorder(uint64_t total, uint64_t base_steps, int online, int stop_at_call) {
  Recorder r;
  memset(&r, 0, sizeof r);
  r.total = total;
  r.base_steps = base_steps;
  r.online = online;
  r.stop_at_call = stop_at_call;
  r.ok = 1;
  return r;
}

static int record_progress(const mofb_train_progress *p, void *user_data) {
  Recorder *r = (Recorder *)user_data;
  if (p->struct_size != sizeof *p) r->ok = 0;
  if (p->total != r->total || p->done > p->total) r->ok = 0;
  if (r->online && p->env_steps != r->base_steps + p->done) r->ok = 0;
  if (!(p->elapsed_seconds >= 0.0)) r->ok = 0;
  if (!isfinite(p->loss_fb_offdiag) || !isfinite(p->loss_fb_diag) || !isfinite(p->loss_ortho) ||
      !isfinite(p->ortho_error)) {
    r->ok = 0;
  }
  if (r->calls > 0) {
    if (p->done <= r->last_done || p->env_steps < r->last_env_steps ||
        p->updates < r->last_updates || p->episodes < r->last_episodes ||
        p->elapsed_seconds < r->last_elapsed) {
      r->ok = 0;
    }
  }
  r->calls++;
  r->last_done = p->done;
  r->last_env_steps = p->env_steps;
  r->last_updates = p->updates;
  r->last_episodes = p->episodes;
  r->last_elapsed = p->elapsed_seconds;
  return r->stop_at_call != 0 && r->calls >= r->stop_at_call;
}

/* --- Versioned structs -------------------------------------------------------------------- */

static void test_options_init(void **state) {
  static const mofb_agent_options from_macro = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent_options opts;
  (void)state;
  memset(&opts, 0xA5, sizeof opts);
  expect_ok(mofb_agent_options_init(&opts, sizeof opts)); /* (resolves the PLT entry) */
  memset(&opts, 0xA5, sizeof opts);
  dirty_stack();
  expect_ok(mofb_agent_options_init(&opts, sizeof opts));
  /* The whole struct, padding before `seed` included, agrees byte for byte. */
  assert_memory_equal(&opts, &from_macro, sizeof opts);
  assert_int_equal(opts.struct_size, sizeof(mofb_agent_options));
  assert_int_equal(opts.encoding, MOFB_ENCODING_ONE_HOT);
  assert_int_equal(opts.z_dim, 100);
  assert_int_equal(opts.f_hidden, 128);
  assert_int_equal(opts.b_hidden, 128);
  assert_int_equal(opts.seed, 0);
  assert_int_equal(opts.num_threads, 1);

  expect_error(mofb_agent_options_init(NULL, sizeof opts), MOFB_EINVAL, "opts");
  expect_error(mofb_agent_options_init(&opts, 0), MOFB_EVERSION, "struct_size");
  expect_error(mofb_agent_options_init(&opts, sizeof opts - 1), MOFB_EVERSION, "struct_size");
  expect_error(mofb_agent_options_init(&opts, 4), MOFB_EVERSION, "struct_size");
  expect_error(mofb_agent_options_init(&opts, sizeof opts + 8), MOFB_EVERSION, "struct_size");
  expect_error(mofb_agent_options_init(&opts, (size_t)-1), MOFB_EVERSION, "struct_size");
}

/* A caller compiled against a newer header: the options followed by fields we do not know. */
typedef struct {
  mofb_agent_options base;
  unsigned char tail[16];
} NewerOptions;

static void test_options_struct_size(void **state) {
  static const double low[2] = {0, 0}, high[2] = {10, 10};
  mofb_env *env = make_env("dst-convex");
  mofb_agent_options opts = small_options(MOFB_ENCODING_ONE_HOT, 7);
  NewerOptions newer;
  mofb_agent *agent = SENTINEL_AGENT;
  mofb_agent_info info;
  (void)state;

  opts.struct_size = 4;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_EVERSION, "opts");
  assert_null(agent);
  agent = SENTINEL_AGENT;
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, high, 2, &opts), MOFB_EVERSION,
               "opts");
  assert_null(agent);
  opts.struct_size = 32; /* the 1.0 struct (40 bytes) without `num_threads` */
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_EVERSION, "opts");
  opts.struct_size = 0;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_EVERSION, "opts");

  /* Larger with a non-zero tail: an option this library does not know is set. */
  memset(&newer, 0, sizeof newer);
  newer.base = small_options(MOFB_ENCODING_ONE_HOT, 7);
  newer.base.z_dim = 12;
  newer.base.struct_size = (uint32_t)sizeof newer;
  newer.tail[15] = 1;
  agent = SENTINEL_AGENT;
  expect_error(mofb_agent_create(&agent, env, &newer.base), MOFB_EVERSION, "opts");
  assert_null(agent);
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, high, 2, &newer.base), MOFB_EVERSION,
               "opts");
  newer.tail[15] = 0;
  newer.tail[0] = 0x80;
  expect_error(mofb_agent_create(&agent, env, &newer.base), MOFB_EVERSION, "opts");

  /* Larger with a zero tail: accepted, and the known fields are honoured. */
  newer.tail[0] = 0;
  expect_ok(mofb_agent_create(&agent, env, &newer.base));
  assert_non_null(agent);
  info = info_of(agent);
  assert_int_equal(info.z_dim, 12);
  assert_int_equal(info.seed, 7);
  assert_int_equal(info.f_hidden, HIDDEN);
  mofb_agent_destroy(agent);
  agent = NULL;
  expect_ok(mofb_agent_create_for_spaces(&agent, 2, 4, low, high, 2, &newer.base));
  assert_int_equal(info_of(agent).z_dim, 12);
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

static void test_create_defaults(void **state) {
  mofb_env *env = make_env("dst-convex");
  mofb_agent *agent = NULL;
  mofb_agent_info info;
  (void)state;
  expect_ok(mofb_agent_create(&agent, env, NULL));
  info = info_of(agent);
  assert_int_equal(info.struct_size, sizeof info);
  assert_int_equal(info.obs_dim, 2);
  assert_int_equal(info.num_actions, 4);
  assert_int_equal(info.reward_dim, 2);
  assert_int_equal(info.z_dim, 100);
  assert_int_equal(info.f_hidden, 128);
  assert_int_equal(info.b_hidden, 128);
  assert_int_equal(info.encoding, MOFB_ENCODING_ONE_HOT);
  assert_int_equal(info.seed, 0);
  assert_int_equal(info.env_steps, 0);
  assert_int_equal(info.updates, 0);
  assert_int_equal(info.episodes, 0);
  assert_int_equal(info.transitions, 0);
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

static void test_create_bad_arguments(void **state) {
  mofb_env *env = make_env("dst-convex");
  mofb_agent_options opts = small_options(MOFB_ENCODING_ONE_HOT, 0);
  mofb_agent *agent = SENTINEL_AGENT;
  (void)state;
  expect_error(mofb_agent_create(NULL, env, &opts), MOFB_EINVAL, "out");
  expect_error(mofb_agent_create(&agent, NULL, &opts), MOFB_EINVAL, "env");
  assert_null(agent);
  opts.encoding = 3;
  agent = SENTINEL_AGENT;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_EINVAL, "encoding");
  assert_null(agent);
  opts.encoding = -1;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_EINVAL, "encoding");
  opts = small_options(MOFB_ENCODING_ONE_HOT, 0);
  opts.z_dim = 0;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_ERANGE, "z_dim");
  opts = small_options(MOFB_ENCODING_ONE_HOT, 0);
  opts.f_hidden = 0;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_ERANGE, "f_hidden");
  opts = small_options(MOFB_ENCODING_ONE_HOT, 0);
  opts.b_hidden = 0;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_ERANGE, "b_hidden");
  assert_null(agent);
  opts = small_options(MOFB_ENCODING_ONE_HOT, 0);
  opts.num_threads = 1025;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_ERANGE, "num_threads");
  assert_null(agent);
  opts.num_threads = UINT32_MAX;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_ERANGE, "num_threads");
  mofb_env_destroy(env);
}

static void test_set_threads(void **state) {
  mofb_env *env = make_env("dst-convex");
  mofb_agent_options opts = small_options(MOFB_ENCODING_ONE_HOT, 0);
  mofb_agent *agent = NULL;
  (void)state;
  opts.num_threads = 0; /* one per CPU */
  expect_ok(mofb_agent_create(&agent, env, &opts));
  expect_error(mofb_agent_set_threads(NULL, 2), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_set_threads(agent, 5000), MOFB_ERANGE, "num_threads");
  expect_ok(mofb_agent_set_threads(agent, 0));
  expect_ok(mofb_agent_set_threads(agent, 2));
  expect_ok(mofb_agent_set_threads(agent, 1));
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

static void test_create_for_spaces_bad_arguments(void **state) {
  const double low[2] = {0, 0}, high[2] = {10, 10};
  const double nan_low[2] = {0, NAN}, inf_high[2] = {INFINITY, 10};
  const double frac_high[2] = {10, 9.5}, inf_low[2] = {-INFINITY, 0};
  const double flat_high[2] = {10, 0};
  const double wide_high[2] = {2047, 2047};
  mofb_agent_options one_hot = small_options(MOFB_ENCODING_ONE_HOT, 0);
  mofb_agent_options scaled = small_options(MOFB_ENCODING_SCALED, 0);
  mofb_agent_options raw = small_options(MOFB_ENCODING_RAW, 0);
  mofb_agent *agent = SENTINEL_AGENT;
  (void)state;

  expect_error(mofb_agent_create_for_spaces(NULL, 2, 4, low, high, 2, &one_hot), MOFB_EINVAL,
               "out");
  expect_error(mofb_agent_create_for_spaces(&agent, 0, 4, low, high, 2, &one_hot), MOFB_EINVAL,
               "obs_dim");
  assert_null(agent);
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 0, low, high, 2, &one_hot), MOFB_EINVAL,
               "num_actions");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 5000, low, high, 2, &one_hot), MOFB_ERANGE,
               "num_actions");
  one_hot.encoding = 9;
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, high, 2, &one_hot), MOFB_EINVAL,
               "encoding");
  one_hot.encoding = MOFB_ENCODING_ONE_HOT;
  /* bounds_len must be obs_dim. */
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, high, 1, &one_hot), MOFB_ERANGE,
               "bounds_len");
  expect_error(mofb_agent_create_for_spaces(&agent, 1, 4, low, high, 2, &raw), MOFB_ERANGE,
               "bounds_len");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, high, 0, &one_hot), MOFB_ERANGE,
               "bounds_len");
  /* NULL bounds with a non-zero length. */
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, NULL, high, 2, &one_hot), MOFB_EINVAL,
               "obs_low");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, NULL, 2, &one_hot), MOFB_EINVAL,
               "obs_high");
  /* NaN and infinite bounds, whatever the encoding. */
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, nan_low, high, 2, &one_hot), MOFB_EINVAL,
               "obs_low[1]");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, inf_high, 2, &one_hot), MOFB_EINVAL,
               "obs_high[0]");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, inf_low, high, 2, &one_hot), MOFB_EINVAL,
               "obs_low[0]");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, nan_low, high, 2, &raw), MOFB_EINVAL,
               "obs_low[1]");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, inf_high, 2, &scaled), MOFB_EINVAL,
               "obs_high[0]");
  /* The one-hot layout needs integer bounds; scaled and one-hot need high > low. */
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, frac_high, 2, &one_hot), MOFB_EINVAL,
               "integer");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, flat_high, 2, &one_hot), MOFB_EINVAL,
               "bounds");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, flat_high, 2, &scaled), MOFB_EINVAL,
               "bounds");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, low, wide_high, 2, &one_hot), MOFB_ERANGE,
               "cells");
  /* Without bounds only the raw encoding works. */
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, NULL, NULL, 0, &one_hot), MOFB_EINVAL,
               "bounds");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, NULL, NULL, 0, NULL), MOFB_EINVAL,
               "bounds");
  expect_error(mofb_agent_create_for_spaces(&agent, 2, 4, NULL, NULL, 0, &scaled), MOFB_EINVAL,
               "bounds");
  assert_null(agent);

  /* What does work. */
  expect_ok(mofb_agent_create_for_spaces(&agent, 2, 4, NULL, NULL, 0, &raw));
  assert_int_equal(info_of(agent).encoding, MOFB_ENCODING_RAW);
  assert_int_equal(info_of(agent).reward_dim, 0);
  mofb_agent_destroy(agent);
  expect_ok(mofb_agent_create_for_spaces(&agent, 2, 4, low, frac_high, 2, &scaled));
  assert_int_equal(info_of(agent).encoding, MOFB_ENCODING_SCALED);
  mofb_agent_destroy(agent);
  expect_ok(mofb_agent_create_for_spaces(&agent, 2, 4, low, high, 2, &one_hot));
  assert_int_equal(info_of(agent).num_actions, 4);
  mofb_agent_destroy(agent);
}

static void test_create_one_hot_on_unbounded_env(void **state) {
  Walk walk = {0};
  mofb_env *env = make_walk_env(&walk, 2);
  mofb_agent_options opts = small_options(MOFB_ENCODING_ONE_HOT, 0);
  mofb_agent *agent = SENTINEL_AGENT;
  (void)state;
  /* A user-defined environment's observations are unbounded: no one-hot layout exists. */
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_EINVAL, "bounds");
  assert_null(agent);
  expect_error(mofb_agent_create(&agent, env, NULL), MOFB_EINVAL, "bounds");
  opts.encoding = MOFB_ENCODING_SCALED;
  expect_error(mofb_agent_create(&agent, env, &opts), MOFB_EINVAL, "bounds");
  assert_null(agent);
  /* The raw encoding trains on it. */
  opts.encoding = MOFB_ENCODING_RAW;
  expect_ok(mofb_agent_create(&agent, env, &opts));
  set_small_params(agent);
  expect_ok(mofb_agent_train(agent, env, 150, 0, NULL, NULL));
  assert_int_equal(info_of(agent).env_steps, 150);
  assert_int_equal(info_of(agent).episodes, 30);
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

static void test_destroy_null(void **state) {
  (void)state;
  mofb_agent_destroy(NULL);
}

static void test_get_info(void **state) {
  typedef struct {
    mofb_agent_info base;
    unsigned char tail[16];
  } NewerInfo;
  static const double low[3] = {-1, 0, 2}, high[3] = {1, 5, 3};
  mofb_agent *agent = make_spaces_agent(3, 5, low, high, 3, MOFB_ENCODING_SCALED, 42);
  mofb_agent_info info = MOFB_AGENT_INFO_INIT;
  NewerInfo newer;
  size_t i;
  (void)state;

  expect_error(mofb_agent_get_info(NULL, agent), MOFB_EINVAL, "out");
  expect_error(mofb_agent_get_info(&info, NULL), MOFB_EINVAL, "agent");
  info.struct_size = 8;
  expect_error(mofb_agent_get_info(&info, agent), MOFB_EVERSION, "struct_size");
  info.struct_size = 0;
  expect_error(mofb_agent_get_info(&info, agent), MOFB_EVERSION, "struct_size");
  info.struct_size = 64; /* the 1.0 struct (72 bytes) without `transitions` */
  expect_error(mofb_agent_get_info(&info, agent), MOFB_EVERSION, "struct_size");

  info = info_of(agent);
  assert_int_equal(info.struct_size, sizeof info);
  assert_int_equal(info.obs_dim, 3);
  assert_int_equal(info.num_actions, 5);
  assert_int_equal(info.reward_dim, 0);
  assert_int_equal(info.z_dim, Z_DIM);
  assert_int_equal(info.f_hidden, HIDDEN);
  assert_int_equal(info.b_hidden, HIDDEN);
  assert_int_equal(info.encoding, MOFB_ENCODING_SCALED);
  assert_int_equal(info.seed, 42);
  assert_int_equal(info.transitions, 0);

  /* A newer caller's struct: only the known part is written, the tail is left alone. */
  memset(&newer, 0xA5, sizeof newer);
  newer.base.struct_size = (uint32_t)sizeof newer;
  expect_ok(mofb_agent_get_info(&newer.base, agent));
  assert_int_equal(newer.base.struct_size, sizeof newer);
  assert_int_equal(newer.base.obs_dim, 3);
  assert_int_equal(newer.base.seed, 42);
  for (i = 0; i < sizeof newer.tail; ++i) assert_int_equal(newer.tail[i], 0xA5);
  mofb_agent_destroy(agent);
}

/* --- Hyperparameters --------------------------------------------------------------------- */

static void test_param_info(void **state) {
  const size_t count = mofb_agent_param_count();
  mofb_agent *agent = make_dst_spaces_agent(0);
  mofb_param_info info = MOFB_PARAM_INFO_INIT;
  size_t i, j;
  (void)state;
  assert_true(count > 0);
  assert_true(count < 1000);
  for (i = 0; i < count; ++i) {
    mofb_param_info other = MOFB_PARAM_INFO_INIT;
    double value = NAN;
    memset(&info, 0xA5, sizeof info);
    info.struct_size = (uint32_t)sizeof info;
    expect_ok(mofb_agent_param_info(&info, i));
    assert_int_equal(info.struct_size, sizeof info);
    assert_non_null(info.name);
    assert_true(strlen(info.name) > 0);
    assert_non_null(info.description);
    assert_true(strlen(info.description) > 0);
    assert_true(info.integer == 0 || info.integer == 1);
    assert_true(isfinite(info.min_value) && isfinite(info.max_value));
    assert_true(info.min_value <= info.max_value);
    assert_true(info.default_value >= info.min_value);
    assert_true(info.default_value <= info.max_value);
    if (info.integer) {
      assert_true(info.default_value == floor(info.default_value));
      assert_true(info.min_value == floor(info.min_value));
    }
    for (j = 0; j < i; ++j) {
      expect_ok(mofb_agent_param_info(&other, j));
      assert_string_not_equal(info.name, other.name);
    }
    /* A fresh agent holds the default of every parameter it was not given. */
    expect_ok(mofb_agent_get_param(&value, agent, info.name));
    if (strcmp(info.name, "batch_size") != 0 && strcmp(info.name, "random_steps") != 0) {
      expect_double_eq(value, info.default_value);
    }
  }
  expect_error(mofb_agent_param_info(&info, count), MOFB_ERANGE, "index");
  expect_error(mofb_agent_param_info(&info, (size_t)-1), MOFB_ERANGE, "index");
  expect_error(mofb_agent_param_info(NULL, 0), MOFB_EINVAL, "out");
  info.struct_size = 4;
  expect_error(mofb_agent_param_info(&info, 0), MOFB_EVERSION, "struct_size");
  info.struct_size = (uint32_t)sizeof info - 8;
  expect_error(mofb_agent_param_info(&info, 0), MOFB_EVERSION, "struct_size");
  mofb_agent_destroy(agent);
}

static void test_param_get_set_errors(void **state) {
  mofb_agent *agent = make_dst_spaces_agent(0);
  double value = -1.0;
  (void)state;
  expect_error(mofb_agent_get_param(NULL, agent, "gamma"), MOFB_EINVAL, "out");
  expect_error(mofb_agent_get_param(&value, NULL, "gamma"), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_get_param(&value, agent, NULL), MOFB_EINVAL, "name");
  expect_error(mofb_agent_get_param(&value, agent, "no_such_param"), MOFB_ENOTFOUND,
               "no_such_param");
  expect_error(mofb_agent_get_param(&value, agent, ""), MOFB_ENOTFOUND, "hyperparameter");
  expect_error(mofb_agent_get_param(&value, agent, "Gamma"), MOFB_ENOTFOUND, "Gamma");
  assert_true(value == -1.0);

  expect_error(mofb_agent_set_param(NULL, "gamma", 0.9), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_set_param(agent, NULL, 0.9), MOFB_EINVAL, "name");
  expect_error(mofb_agent_set_param(agent, "no_such_param", 0.9), MOFB_ENOTFOUND, "no_such_param");
  expect_error(mofb_agent_set_param(agent, "gamma", 1.5), MOFB_ERANGE, "gamma");
  expect_error(mofb_agent_set_param(agent, "gamma", -0.1), MOFB_ERANGE, "gamma");
  expect_error(mofb_agent_set_param(agent, "gamma", NAN), MOFB_EINVAL, "gamma");
  expect_error(mofb_agent_set_param(agent, "gamma", INFINITY), MOFB_EINVAL, "gamma");
  expect_error(mofb_agent_set_param(agent, "batch_size", 16.5), MOFB_EINVAL, "batch_size");
  expect_error(mofb_agent_set_param(agent, "batch_size", 1), MOFB_ERANGE, "batch_size");
  expect_error(mofb_agent_set_param(agent, "batch_size", -INFINITY), MOFB_EINVAL, "batch_size");
  expect_error(mofb_agent_set_param(agent, "target_reduction_mean", 0.5), MOFB_EINVAL,
               "target_reduction_mean");
  expect_error(mofb_agent_set_param(agent, "learning_rate_f", 0.0), MOFB_ERANGE, "learning_rate_f");

  /* Failed sets change nothing; a successful one is read back. */
  expect_ok(mofb_agent_get_param(&value, agent, "gamma"));
  expect_double_eq(value, 0.9);
  expect_ok(mofb_agent_get_param(&value, agent, "batch_size"));
  expect_double_eq(value, 16.0);
  expect_ok(mofb_agent_set_param(agent, "gamma", 0.5));
  expect_ok(mofb_agent_get_param(&value, agent, "gamma"));
  expect_double_eq(value, 0.5);
  expect_ok(mofb_agent_set_param(agent, "batch_size", 24));
  expect_ok(mofb_agent_get_param(&value, agent, "batch_size"));
  expect_double_eq(value, 24.0);
  expect_ok(mofb_agent_set_param(agent, "target_reduction_mean", 0));
  expect_ok(mofb_agent_get_param(&value, agent, "target_reduction_mean"));
  expect_double_eq(value, 0.0);
  mofb_agent_destroy(agent);
}

/* Every parameter: both bounds are accepted (inclusive), just outside them is MOFB_ERANGE,
 * NaN is MOFB_EINVAL, a fraction of a whole-number parameter is MOFB_EINVAL. */
static void test_param_every_bound(void **state) {
  const size_t count = mofb_agent_param_count();
  mofb_agent *agent = make_dst_spaces_agent(0);
  size_t i;
  (void)state;
  for (i = 0; i < count; ++i) {
    mofb_param_info info = MOFB_PARAM_INFO_INIT;
    double value = NAN, span;
    expect_ok(mofb_agent_param_info(&info, i));
    span = 1.0 + fabs(info.max_value);
    expect_ok(mofb_agent_set_param(agent, info.name, info.min_value));
    expect_ok(mofb_agent_get_param(&value, agent, info.name));
    expect_double_eq(value, info.min_value);
    expect_ok(mofb_agent_set_param(agent, info.name, info.max_value));
    expect_ok(mofb_agent_get_param(&value, agent, info.name));
    expect_double_eq(value, info.max_value);
    expect_error(mofb_agent_set_param(agent, info.name, info.max_value + span), MOFB_ERANGE,
                 info.name);
    expect_error(mofb_agent_set_param(agent, info.name, info.min_value - 1.0), MOFB_ERANGE,
                 info.name);
    expect_error(mofb_agent_set_param(agent, info.name, NAN), MOFB_EINVAL, info.name);
    if (info.integer && info.min_value + 0.5 <= info.max_value) {
      expect_error(mofb_agent_set_param(agent, info.name, info.min_value + 0.5), MOFB_EINVAL,
                   info.name);
    }
    expect_ok(mofb_agent_get_param(&value, agent, info.name));
    expect_double_eq(value, info.max_value);
    expect_ok(mofb_agent_set_param(agent, info.name, info.default_value));
    expect_ok(mofb_agent_get_param(&value, agent, info.name));
    expect_double_eq(value, info.default_value);
  }
  mofb_agent_destroy(agent);
}

static void test_replay_capacity(void **state) {
  mofb_agent *agent = make_dst_spaces_agent(0);
  double obs[2 * 20], next_obs[2 * 20], value = 0.0;
  int32_t actions[20], terminals[20];
  int i;
  (void)state;
  for (i = 0; i < 20; ++i) {
    obs[2 * i] = i % 11;
    obs[2 * i + 1] = 0;
    next_obs[2 * i] = i % 11;
    next_obs[2 * i + 1] = 1;
    actions[i] = 3;
    terminals[i] = 0;
  }
  /* Before any data the capacity can change. */
  expect_ok(mofb_agent_set_param(agent, "replay_capacity", 5000));
  expect_ok(mofb_agent_set_param(agent, "replay_capacity", 16));
  expect_ok(mofb_agent_add_transitions(agent, obs, 40, actions, next_obs, 40, terminals, 20));
  /* The oldest transitions are dropped beyond the capacity. */
  assert_int_equal(transitions_of(agent), 16);
  expect_error(mofb_agent_set_param(agent, "replay_capacity", 100), MOFB_ESTATE, "replay_capacity");
  expect_error(mofb_agent_set_param(agent, "replay_capacity", 16), MOFB_ESTATE, "replay_capacity");
  expect_ok(mofb_agent_get_param(&value, agent, "replay_capacity"));
  expect_double_eq(value, 16.0);
  assert_int_equal(transitions_of(agent), 16);
  /* Other parameters still change. */
  expect_ok(mofb_agent_set_param(agent, "gamma", 0.9));
  mofb_agent_destroy(agent);
}

/* --- Online training --------------------------------------------------------------------- */

static void test_train_bad_arguments(void **state) {
  mofb_env *dst = make_env("dst-convex");
  mofb_env *ftn = make_env("ftn-6");
  Walk walk = {0};
  mofb_env *walk3 = make_walk_env(&walk, 3);
  mofb_agent *agent = make_agent(dst, MOFB_ENCODING_ONE_HOT, 0);
  mofb_agent_info info;
  (void)state;
  expect_error(mofb_agent_train(NULL, dst, 10, 0, NULL, NULL), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_train(agent, NULL, 10, 0, NULL, NULL), MOFB_EINVAL, "env");
  /* ftn-6 has 2 actions, DST 4 (both have 2-dimensional observations). */
  expect_error(mofb_agent_train(agent, ftn, 10, 0, NULL, NULL), MOFB_EINVAL, "environment");
  expect_error(mofb_agent_train(agent, ftn, 10, 0, NULL, NULL), MOFB_EINVAL, "ftn-6");
  expect_error(mofb_agent_train(agent, walk3, 10, 0, NULL, NULL), MOFB_EINVAL, "environment");
  info = info_of(agent);
  assert_int_equal(info.env_steps, 0);
  assert_int_equal(info.transitions, 0);
  assert_int_equal(walk.t, 0);
  /* Zero steps is a no-op, and the right environment trains. */
  expect_ok(mofb_agent_train(agent, dst, 0, 0, NULL, NULL));
  assert_int_equal(info_of(agent).env_steps, 0);
  expect_ok(mofb_agent_train(agent, dst, 50, 0, NULL, NULL));
  info = info_of(agent);
  assert_int_equal(info.env_steps, 50);
  assert_int_equal(info.transitions, 50);
  /* Still refused after training, and nothing was collected. */
  expect_error(mofb_agent_train(agent, ftn, 10, 0, NULL, NULL), MOFB_EINVAL, "environment");
  assert_int_equal(info_of(agent).env_steps, 50);
  mofb_agent_destroy(agent);
  mofb_env_destroy(walk3);
  mofb_env_destroy(ftn);
  mofb_env_destroy(dst);
}

/* dst-mirrored has DST's dimensions but a wider grid (columns 0 .. 19): its observations do
 * not fit the one-hot layout of a dst-convex agent. The call must be refused up front, like
 * an environment with other dimensions, without storing transitions the agent cannot encode. */
static void test_train_rejects_env_outside_one_hot_layout(void **state) {
  mofb_env *convex = make_env("dst-convex");
  mofb_env *mirrored = make_env("dst-mirrored");
  mofb_agent *agent = make_agent(convex, MOFB_ENCODING_ONE_HOT, 0);
  mofb_status status, again_online, again_offline;
  uint64_t transitions;
  int names_environment;
  (void)state;
  expect_ok(mofb_agent_train(agent, convex, 100, 0, NULL, NULL));
  mofb_clear_error();
  status = mofb_agent_train(agent, mirrored, 400, 0, NULL, NULL);
  names_environment = strstr(mofb_last_error(), "environment") != NULL;
  transitions = transitions_of(agent);
  if (status != MOFB_EINVAL || !names_environment || transitions != 100) {
    print_error(
        "training a dst-convex one-hot agent on dst-mirrored returned %d (%s): \"%s\"; "
        "stored transitions 100 -> %llu\n",
        (int)status, mofb_status_str(status), mofb_last_error(), (unsigned long long)transitions);
  }
  /* The agent stays usable on its own environment. */
  again_online = mofb_agent_train(agent, convex, 100, 0, NULL, NULL);
  if (again_online != MOFB_OK) print_error("then on dst-convex: \"%s\"\n", mofb_last_error());
  again_offline = mofb_agent_train_offline(agent, 5, 0, NULL, NULL);
  if (again_offline != MOFB_OK) print_error("then offline: \"%s\"\n", mofb_last_error());
  mofb_agent_destroy(agent);
  mofb_env_destroy(mirrored);
  mofb_env_destroy(convex);
  assert_int_equal(status, MOFB_EINVAL);
  assert_true(names_environment);
  assert_int_equal(transitions, 100);
  assert_int_equal(again_online, MOFB_OK);
  assert_int_equal(again_offline, MOFB_OK);
}

/* An agent never keeps a pointer to an environment (agent.h): a brand-new environment starts
 * with a reset, even when it happens to be allocated where a destroyed one lived (which the
 * allocator often does: the loop gives it many chances). */
static void test_train_fresh_env_after_destroy(void **state) {
  mofb_env *env = make_env("dst-convex");
  mofb_agent *agent = make_agent(env, MOFB_ENCODING_ONE_HOT, 0);
  mofb_status status = MOFB_OK;
  int round, failed_round = -1;
  uint64_t env_steps;
  (void)state;
  for (round = 0; round < 20 && status == MOFB_OK; ++round) {
    status = mofb_agent_train(agent, env, 5, 0, NULL, NULL); /* stops mid-episode */
    if (status != MOFB_OK) {
      failed_round = round;
      print_error("round %d: %s\n", round, mofb_last_error());
    }
    mofb_env_destroy(env);
    env = make_env("dst-convex");
  }
  env_steps = info_of(agent).env_steps;
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
  assert_int_equal(failed_round, -1);
  assert_int_equal(status, MOFB_OK);
  assert_int_equal(env_steps, 100);
}

static void test_progress_cancel_online(void **state) {
  mofb_env *env = make_env("dst-convex");
  mofb_agent *agent = make_agent(env, MOFB_ENCODING_ONE_HOT, 1);
  Recorder r = recorder(400, 0, 1, 3);
  mofb_agent_info info;
  (void)state;
  expect_error(mofb_agent_train(agent, env, 400, 50, record_progress, &r), MOFB_ECANCELED,
               "progress callback");
  assert_true(r.ok);
  assert_int_equal(r.calls, 3);
  assert_int_equal(r.last_done, 150);
  info = info_of(agent);
  assert_true(info.env_steps < 400);
  assert_int_equal(info.env_steps, 150);
  assert_int_equal(info.transitions, 150);
  /* The agent is consistent: training continues where it stopped. */
  r = recorder(250, 150, 1, 0);
  expect_ok(mofb_agent_train(agent, env, 250, 100, record_progress, &r));
  assert_true(r.ok);
  assert_int_equal(r.calls, 3); /* 100, 200, and the end (250) */
  assert_int_equal(r.last_done, 250);
  info = info_of(agent);
  assert_int_equal(info.env_steps, 400);
  assert_int_equal(r.last_updates, info.updates);
  assert_int_equal(r.last_episodes, info.episodes);
  assert_true(info.updates > 0);
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

static void test_progress_reports(void **state) {
  mofb_env *env = make_env("dst-convex");
  mofb_agent *agent = make_agent(env, MOFB_ENCODING_ONE_HOT, 2);
  Recorder r = recorder(300, 0, 1, 0);
  (void)state;
  /* Every 40 steps, then once at the end. */
  expect_ok(mofb_agent_train(agent, env, 300, 40, record_progress, &r));
  assert_true(r.ok);
  assert_int_equal(r.calls, 8);
  assert_int_equal(r.last_done, 300);
  assert_int_equal(r.last_env_steps, 300);
  /* report_every 0: only at the end. A non-zero return at the end is no cancellation. */
  r = recorder(60, 300, 1, 1);
  expect_ok(mofb_agent_train(agent, env, 60, 0, record_progress, &r));
  assert_true(r.ok);
  assert_int_equal(r.calls, 1);
  assert_int_equal(r.last_done, 60);
  /* report_every larger than the call. */
  r = recorder(30, 360, 1, 0);
  expect_ok(mofb_agent_train(agent, env, 30, 1000, record_progress, &r));
  assert_int_equal(r.calls, 1);
  assert_true(r.ok);
  /* Zero steps still report once, with done == total == 0. */
  r = recorder(0, 390, 1, 0);
  expect_ok(mofb_agent_train(agent, env, 0, 10, record_progress, &r));
  assert_true(r.calls <= 1);
  assert_true(r.ok);
  assert_int_equal(info_of(agent).env_steps, 390);
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

/* Training in two chunks continues the first: the same calls in one go give the same agent. */
static void test_train_two_chunks(void **state) {
  mofb_env *env_a = make_env("dst-convex");
  mofb_env *env_b = make_env("dst-convex");
  mofb_agent *one_go = make_agent(env_a, MOFB_ENCODING_ONE_HOT, 5);
  mofb_agent *chunked = make_agent(env_b, MOFB_ENCODING_ONE_HOT, 5);
  mofb_agent *other_seed = make_agent(env_a, MOFB_ENCODING_ONE_HOT, 6);
  mofb_agent_info a, b;
  DstAnswers *answers_a = (DstAnswers *)malloc(sizeof *answers_a);
  DstAnswers *answers_b = (DstAnswers *)malloc(sizeof *answers_b);
  (void)state;
  assert_non_null(answers_a);
  assert_non_null(answers_b);
  expect_ok(mofb_agent_train(one_go, env_a, 300, 0, NULL, NULL));
  expect_ok(mofb_agent_train(chunked, env_b, 130, 0, NULL, NULL));
  expect_ok(mofb_agent_train(chunked, env_b, 170, 0, NULL, NULL));
  a = info_of(one_go);
  b = info_of(chunked);
  assert_int_equal(b.env_steps, 300);
  assert_int_equal(a.env_steps, b.env_steps);
  assert_int_equal(a.updates, b.updates);
  assert_int_equal(a.episodes, b.episodes);
  assert_int_equal(a.transitions, b.transitions);
  assert_true(b.updates > 0);
  dst_answers(answers_a, one_go);
  dst_answers(answers_b, chunked);
  assert_memory_equal(answers_a, answers_b, sizeof *answers_a);
  /* (The comparison can fail: another seed gives other answers.) */
  expect_ok(mofb_agent_train(other_seed, env_a, 300, 0, NULL, NULL));
  dst_answers(answers_b, other_seed);
  assert_memory_not_equal(answers_a->q, answers_b->q, sizeof answers_a->q);
  free(answers_a);
  free(answers_b);
  mofb_agent_destroy(other_seed);
  mofb_agent_destroy(chunked);
  mofb_agent_destroy(one_go);
  mofb_env_destroy(env_b);
  mofb_env_destroy(env_a);
}

/* --- Offline training -------------------------------------------------------------------- */

/* Steps dst-convex by hand with pseudo-random actions; writes n transitions. Returns the
 * number of terminal transitions. */
static int dst_dataset(double *obs, int32_t *actions, double *next_obs, int32_t *terminals,
                       size_t n) {
  mofb_env *env = make_env("dst-convex");
  uint64_t s = 99;
  double current[2], next[2], reward[2];
  int running = 0, terminal_count = 0;
  size_t i;
  for (i = 0; i < n; ++i) {
    int32_t terminated = 0, truncated = 0;
    const int32_t action = (int32_t)(lcg_next(&s) % 4);
    if (!running) {
      expect_ok(mofb_env_reset(current, 2, env, i));
      running = 1;
    }
    expect_ok(mofb_env_step(next, 2, reward, 2, &terminated, &truncated, env, action));
    obs[2 * i] = current[0];
    obs[2 * i + 1] = current[1];
    next_obs[2 * i] = next[0];
    next_obs[2 * i + 1] = next[1];
    actions[i] = action;
    terminals[i] = terminated ? 1 : 0;
    terminal_count += terminals[i];
    current[0] = next[0];
    current[1] = next[1];
    if (terminated || truncated) running = 0;
  }
  mofb_env_destroy(env);
  return terminal_count;
}

static void test_train_offline_errors(void **state) {
  mofb_agent *agent = make_dst_spaces_agent(0);
  const double obs[4] = {0, 0, 1, 0}, next_obs[4] = {1, 0, 2, 0};
  const int32_t actions[2] = {1, 1}, terminals[2] = {0, 0};
  Recorder r;
  (void)state;
  expect_error(mofb_agent_train_offline(NULL, 10, 0, NULL, NULL), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_train_offline(agent, 10, 0, NULL, NULL), MOFB_ESTATE, "dataset");
  expect_error(mofb_agent_train_offline(agent, 0, 0, NULL, NULL), MOFB_ESTATE, "dataset");
  assert_int_equal(info_of(agent).updates, 0);
  expect_ok(mofb_agent_add_transitions(agent, obs, 4, actions, next_obs, 4, terminals, 2));
  /* Cancelled by the callback after the first report. */
  r = recorder(20, 0, 0, 1);
  expect_error(mofb_agent_train_offline(agent, 20, 5, record_progress, &r), MOFB_ECANCELED,
               "progress callback");
  assert_true(r.ok);
  assert_int_equal(r.calls, 1);
  assert_int_equal(info_of(agent).updates, 5);
  /* Reports every 5 updates (the last one counts once). */
  r = recorder(12, 0, 0, 0);
  expect_ok(mofb_agent_train_offline(agent, 12, 5, record_progress, &r));
  assert_true(r.ok);
  assert_int_equal(r.calls, 3);
  assert_int_equal(r.last_done, 12);
  assert_int_equal(r.last_updates, 17);
  assert_int_equal(info_of(agent).updates, 17);
  assert_int_equal(info_of(agent).env_steps, 0);
  mofb_agent_destroy(agent);
}

static void test_add_transitions_errors(void **state) {
  mofb_agent *agent = make_dst_spaces_agent(0);
  double obs[6] = {0, 0, 1, 0, 2, 0}, next_obs[6] = {1, 0, 2, 0, 3, 0};
  int32_t actions[3] = {1, 1, 1}, terminals[3] = {0, 0, 1};
  (void)state;
#define ADD(o, ol, a, n, nl, t, count) mofb_agent_add_transitions(agent, o, ol, a, n, nl, t, count)
  expect_error(mofb_agent_add_transitions(NULL, obs, 6, actions, next_obs, 6, terminals, 3),
               MOFB_EINVAL, "agent");
  /* NULL arrays with non-zero lengths. */
  expect_error(ADD(NULL, 6, actions, next_obs, 6, terminals, 3), MOFB_EINVAL, "obs");
  expect_error(ADD(obs, 6, NULL, next_obs, 6, terminals, 3), MOFB_EINVAL, "actions");
  expect_error(ADD(obs, 6, actions, NULL, 6, terminals, 3), MOFB_EINVAL, "next_obs");
  expect_error(ADD(obs, 6, actions, next_obs, 6, NULL, 3), MOFB_EINVAL, "terminals");
  /* Wrong lengths. */
  expect_error(ADD(obs, 5, actions, next_obs, 6, terminals, 3), MOFB_ERANGE, "obs_len");
  expect_error(ADD(obs, 6, actions, next_obs, 4, terminals, 3), MOFB_ERANGE, "next_obs_len");
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 2), MOFB_ERANGE, "obs_len");
  expect_error(ADD(obs, 0, actions, next_obs, 0, terminals, 3), MOFB_ERANGE, "obs_len");
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, (size_t)-1), MOFB_ERANGE, "overflow");
  assert_int_equal(transitions_of(agent), 0);
  /* NaN and infinities, also in a later transition of a batch whose first one is fine. */
  obs[3] = NAN;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_EINVAL, "obs[3]");
  obs[3] = 0;
  next_obs[4] = INFINITY;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_EINVAL, "next_obs[4]");
  next_obs[4] = -INFINITY;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_EINVAL, "next_obs[4]");
  next_obs[4] = 3;
  assert_int_equal(transitions_of(agent), 0);
  /* Actions out of range. */
  actions[2] = 4;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_ERANGE, "actions[2]");
  actions[2] = -1;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_ERANGE, "actions[2]");
  actions[2] = 1;
  /* Terminals other than 0 and 1. */
  terminals[1] = 2;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_EINVAL, "terminals[1]");
  terminals[1] = -1;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_EINVAL, "terminals[1]");
  terminals[1] = 0;
  assert_int_equal(transitions_of(agent), 0);
  /* One-hot coordinates outside the 11 x 11 layout, or between cells. */
  obs[4] = 11;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_ERANGE, "coordinate");
  obs[4] = 2;
  next_obs[5] = -1;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_ERANGE, "coordinate");
  next_obs[5] = 0.5;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_ERANGE, "coordinate");
  next_obs[5] = 0;
  /* A rejected call adds nothing. */
  assert_int_equal(transitions_of(agent), 0);

  /* Zero transitions: NULL arrays are fine, nothing is added. */
  expect_ok(ADD(NULL, 0, NULL, NULL, 0, NULL, 0));
  assert_int_equal(transitions_of(agent), 0);
  expect_ok(ADD(obs, 6, actions, next_obs, 6, terminals, 3));
  assert_int_equal(transitions_of(agent), 3);
  obs[0] = 12;
  expect_error(ADD(obs, 6, actions, next_obs, 6, terminals, 3), MOFB_ERANGE, "coordinate");
  assert_int_equal(transitions_of(agent), 3);
  assert_int_equal(info_of(agent).reward_dim, 0);
#undef ADD
  mofb_agent_destroy(agent);
}

static void test_add_transitions_raw_and_scaled(void **state) {
  static const double low[2] = {0, 0}, high[2] = {1, 1};
  mofb_agent *raw = make_spaces_agent(2, 3, NULL, NULL, 0, MOFB_ENCODING_RAW, 0);
  mofb_agent *scaled = make_spaces_agent(2, 3, low, high, 2, MOFB_ENCODING_SCALED, 0);
  /* Raw and scaled encodings take any finite value (also outside the scaled bounds). */
  const double obs[4] = {-100.25, 3.5, 0.5, 7}, next_obs[4] = {1e6, -2, 0.75, 0.125};
  const int32_t actions[2] = {0, 2}, terminals[2] = {1, 0};
  (void)state;
  expect_ok(mofb_agent_add_transitions(raw, obs, 4, actions, next_obs, 4, terminals, 2));
  expect_ok(mofb_agent_add_transitions(scaled, obs, 4, actions, next_obs, 4, terminals, 2));
  assert_int_equal(transitions_of(raw), 2);
  assert_int_equal(transitions_of(scaled), 2);
  expect_ok(mofb_agent_train_offline(raw, 3, 0, NULL, NULL));
  expect_ok(mofb_agent_train_offline(scaled, 3, 0, NULL, NULL));
  assert_int_equal(info_of(scaled).updates, 3);
  mofb_agent_destroy(scaled);
  mofb_agent_destroy(raw);
}

static void test_reward_free_into_online_agent(void **state) {
  mofb_agent *agent = make_trained_dst_agent(3, 120);
  const double obs[2] = {0, 0}, next_obs[2] = {1, 0};
  const int32_t action = 1, terminal = 0;
  (void)state;
  assert_int_equal(transitions_of(agent), 120);
  assert_int_equal(info_of(agent).reward_dim, 2);
  expect_error(mofb_agent_add_transitions(agent, obs, 2, &action, next_obs, 2, &terminal, 1),
               MOFB_ESTATE, "reward");
  assert_int_equal(transitions_of(agent), 120);
  /* Zero transitions add nothing and are not a mix. */
  expect_ok(mofb_agent_add_transitions(agent, NULL, 0, NULL, NULL, 0, NULL, 0));
  assert_int_equal(transitions_of(agent), 120);
  mofb_agent_destroy(agent);
}

static int reward_row(double *reward_out, const double *next_obs, size_t obs_len, void *user_data) {
  size_t *calls = (size_t *)user_data;
  if (obs_len != 2) return 77;
  ++*calls;
  *reward_out = next_obs[0]; /* the depth reached */
  return 0;
}

static void test_offline_training_from_dst_dataset(void **state) {
  enum { N = 300 };
  double *obs = (double *)malloc(2 * N * sizeof(double));
  double *next_obs = (double *)malloc(2 * N * sizeof(double));
  int32_t actions[N], terminals[N];
  mofb_agent *agent = make_dst_spaces_agent(11);
  DstAnswers *before = (DstAnswers *)malloc(sizeof *before);
  DstAnswers *after = (DstAnswers *)malloc(sizeof *after);
  Recorder r = recorder(40, 0, 0, 0);
  mofb_agent_info info;
  double z[Z_DIM], weights[2] = {1, 0};
  size_t calls = 0;
  int terminal_count;
  (void)state;
  assert_non_null(obs);
  assert_non_null(next_obs);
  assert_non_null(before);
  assert_non_null(after);
  terminal_count = dst_dataset(obs, actions, next_obs, terminals, N);
  assert_true(terminal_count > 0);
  /* In three chunks. */
  expect_ok(mofb_agent_add_transitions(agent, obs, 200, actions, next_obs, 200, terminals, 100));
  expect_ok(mofb_agent_add_transitions(agent, obs + 200, 200, actions + 100, next_obs + 200, 200,
                                       terminals + 100, 100));
  expect_ok(mofb_agent_add_transitions(agent, obs + 400, 200, actions + 200, next_obs + 400, 200,
                                       terminals + 200, 100));
  assert_int_equal(transitions_of(agent), N);
  dst_answers(before, agent);
  expect_ok(mofb_agent_train_offline(agent, 40, 10, record_progress, &r));
  assert_true(r.ok);
  assert_int_equal(r.calls, 4);
  info = info_of(agent);
  assert_int_equal(info.updates, 40);
  assert_int_equal(info.env_steps, 0);
  assert_int_equal(info.episodes, 0);
  assert_int_equal(info.transitions, N);
  assert_int_equal(info.reward_dim, 0);
  dst_answers(after, agent);
  assert_memory_not_equal(before->q, after->q, sizeof before->q);

  /* A reward-free dataset has no reward vectors: the function form is needed. */
  expect_error(mofb_agent_reward_latent(z, Z_DIM, agent, weights, 2), MOFB_ESTATE,
               "reward_latent_fn");
  expect_error(mofb_agent_reward_latent(z, Z_DIM, agent, weights, 0), MOFB_ESTATE,
               "reward_latent_fn");
  expect_ok(mofb_agent_reward_latent_fn(z, Z_DIM, agent, reward_row, &calls));
  assert_int_equal(calls, N);
  expect_near(norm_of(z, Z_DIM), sqrt((double)Z_DIM), 1e-9);
  free(after);
  free(before);
  free(next_obs);
  free(obs);
  mofb_agent_destroy(agent);
}

/* --- Queries ----------------------------------------------------------------------------- */

static void test_query_errors(void **state) {
  mofb_env *env = make_env("dst-convex");
  mofb_agent *agent = make_agent(env, MOFB_ENCODING_ONE_HOT, 0);
  double obs[4] = {0, 0, 1, 0}, z[2 * Z_DIM], q[8], e[2 * Z_DIM];
  int32_t actions[2];
  int c;
  (void)state;
  for (c = 0; c < 2 * Z_DIM; ++c) z[c] = c % Z_DIM == 0 ? sqrt((double)Z_DIM) : 0.0;

  /* act */
  expect_error(mofb_agent_act(actions, 2, NULL, obs, 4, z, 16), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_act(actions, 0, agent, obs, 0, z, 0), MOFB_ERANGE, "count");
  expect_error(mofb_agent_act(NULL, 2, agent, obs, 4, z, 16), MOFB_EINVAL, "actions_out");
  expect_error(mofb_agent_act(actions, 2, agent, NULL, 4, z, 16), MOFB_EINVAL, "obs");
  expect_error(mofb_agent_act(actions, 2, agent, obs, 3, z, 16), MOFB_ERANGE, "obs_len");
  expect_error(mofb_agent_act(actions, 2, agent, obs, 4, NULL, 16), MOFB_EINVAL, "z");
  expect_error(mofb_agent_act(actions, 2, agent, obs, 4, z, 8), MOFB_ERANGE, "z_len");
  expect_error(mofb_agent_act(actions, 1, agent, obs, 4, z, 8), MOFB_ERANGE, "obs_len");
  expect_error(mofb_agent_act(actions, (size_t)-1, agent, obs, 4, z, 16), MOFB_ERANGE, "overflow");
  obs[3] = NAN;
  expect_error(mofb_agent_act(actions, 2, agent, obs, 4, z, 16), MOFB_EINVAL, "obs[3]");
  obs[3] = INFINITY;
  expect_error(mofb_agent_act(actions, 2, agent, obs, 4, z, 16), MOFB_EINVAL, "obs[3]");
  obs[3] = 0;
  z[9] = NAN;
  expect_error(mofb_agent_act(actions, 2, agent, obs, 4, z, 16), MOFB_EINVAL, "z[9]");
  z[9] = -INFINITY;
  expect_error(mofb_agent_act(actions, 2, agent, obs, 4, z, 16), MOFB_EINVAL, "z[9]");
  z[9] = 0;
  obs[2] = 11;
  expect_error(mofb_agent_act(actions, 2, agent, obs, 4, z, 16), MOFB_ERANGE, "coordinate");
  obs[2] = 0.5;
  expect_error(mofb_agent_act(actions, 2, agent, obs, 4, z, 16), MOFB_ERANGE, "coordinate");
  obs[2] = 1;

  /* q_values */
  expect_error(mofb_agent_q_values(q, 8, NULL, obs, 4, z, 16, 2), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_q_values(q, 0, agent, obs, 0, z, 0, 0), MOFB_ERANGE, "count");
  expect_error(mofb_agent_q_values(NULL, 8, agent, obs, 4, z, 16, 2), MOFB_EINVAL, "q_out");
  expect_error(mofb_agent_q_values(q, 4, agent, obs, 4, z, 16, 2), MOFB_ERANGE, "q_len");
  expect_error(mofb_agent_q_values(q, 8, agent, NULL, 4, z, 16, 2), MOFB_EINVAL, "obs");
  expect_error(mofb_agent_q_values(q, 8, agent, obs, 2, z, 16, 2), MOFB_ERANGE, "obs_len");
  expect_error(mofb_agent_q_values(q, 8, agent, obs, 4, NULL, 16, 2), MOFB_EINVAL, "z");
  expect_error(mofb_agent_q_values(q, 8, agent, obs, 4, z, 15, 2), MOFB_ERANGE, "z_len");
  expect_error(mofb_agent_q_values(q, 8, agent, obs, 4, z, 16, (size_t)-1), MOFB_ERANGE,
               "overflow");
  obs[0] = NAN;
  expect_error(mofb_agent_q_values(q, 8, agent, obs, 4, z, 16, 2), MOFB_EINVAL, "obs[0]");
  obs[0] = 0;
  z[15] = INFINITY;
  expect_error(mofb_agent_q_values(q, 8, agent, obs, 4, z, 16, 2), MOFB_EINVAL, "z[15]");
  z[15] = 0;
  obs[1] = -1;
  expect_error(mofb_agent_q_values(q, 8, agent, obs, 4, z, 16, 2), MOFB_ERANGE, "coordinate");
  obs[1] = 0;

  /* embed */
  expect_error(mofb_agent_embed(e, 16, NULL, obs, 4, 2), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_embed(e, 0, agent, obs, 0, 0), MOFB_ERANGE, "count");
  expect_error(mofb_agent_embed(NULL, 16, agent, obs, 4, 2), MOFB_EINVAL, "z_out");
  expect_error(mofb_agent_embed(e, 8, agent, obs, 4, 2), MOFB_ERANGE, "z_len");
  expect_error(mofb_agent_embed(e, 16, agent, NULL, 4, 2), MOFB_EINVAL, "obs");
  expect_error(mofb_agent_embed(e, 16, agent, obs, 6, 2), MOFB_ERANGE, "obs_len");
  expect_error(mofb_agent_embed(e, 16, agent, obs, 4, (size_t)-1), MOFB_ERANGE, "overflow");
  obs[2] = NAN;
  expect_error(mofb_agent_embed(e, 16, agent, obs, 4, 2), MOFB_EINVAL, "obs[2]");
  obs[2] = 10.5;
  expect_error(mofb_agent_embed(e, 16, agent, obs, 4, 2), MOFB_ERANGE, "coordinate");
  obs[2] = 1;

  /* And the valid calls. */
  expect_ok(mofb_agent_act(actions, 2, agent, obs, 4, z, 16));
  expect_ok(mofb_agent_q_values(q, 8, agent, obs, 4, z, 16, 2));
  expect_ok(mofb_agent_embed(e, 16, agent, obs, 4, 2));
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

static void test_query_shapes_and_argmax(void **state) {
  mofb_agent *agent = make_trained_dst_agent(4, 300);
  DstAnswers *answers = (DstAnswers *)malloc(sizeof *answers);
  double obs[2 * DST_CELLS], zeros[3 * Z_DIM], q[3 * 4 + 1], e[3 * Z_DIM + 1];
  double z[NUM_LATENTS * Z_DIM];
  int32_t actions[4];
  int i, k, a, distinct_actions = 0, seen[4] = {0, 0, 0, 0};
  (void)state;
  assert_non_null(answers);
  dst_cells(obs);
  make_latents(z);
  dst_answers(answers, agent);
  /* act is the argmax of q_values, the lowest action on ties. */
  for (i = 0; i < NUM_LATENTS; ++i) {
    for (k = 0; k < DST_CELLS; ++k) {
      const double *row = &answers->q[i][4 * k];
      int best = 0;
      for (a = 0; a < 4; ++a) assert_true(isfinite(row[a]));
      for (a = 1; a < 4; ++a) {
        if (row[a] > row[best]) best = a;
      }
      assert_int_equal(answers->actions[i][k], best);
      seen[best] = 1;
    }
  }
  for (a = 0; a < 4; ++a) distinct_actions += seen[a];
  assert_true(distinct_actions >= 2);
  /* The zero latent makes every Q value 0: a four-way tie, broken towards action 0. */
  memset(zeros, 0, sizeof zeros);
  q[12] = 1234.5;
  expect_ok(mofb_agent_q_values(q, 12, agent, obs, 6, zeros, 3 * Z_DIM, 3));
  for (a = 0; a < 12; ++a) expect_double_eq(q[a], 0.0);
  expect_double_eq(q[12], 1234.5); /* nothing written past q_len */
  actions[3] = -7;
  expect_ok(mofb_agent_act(actions, 3, agent, obs, 6, zeros, 3 * Z_DIM));
  assert_int_equal(actions[0], 0);
  assert_int_equal(actions[1], 0);
  assert_int_equal(actions[2], 0);
  assert_int_equal(actions[3], -7);
  e[3 * Z_DIM] = 1234.5;
  expect_ok(mofb_agent_embed(e, 3 * Z_DIM, agent, obs, 6, 3));
  expect_double_eq(e[3 * Z_DIM], 1234.5);
  /* One row at a time agrees with the batch (to float rounding). */
  for (k = 0; k < DST_CELLS; k += 17) {
    double q1[4], e1[Z_DIM];
    expect_ok(mofb_agent_q_values(q1, 4, agent, &obs[2 * k], 2, z, Z_DIM, 1));
    for (a = 0; a < 4; ++a) {
      const double batch = answers->q[0][4 * k + a];
      expect_near(q1[a], batch, 1e-5 * (1.0 + fabs(batch)));
    }
    expect_ok(mofb_agent_embed(e1, Z_DIM, agent, &obs[2 * k], 2, 1));
    for (a = 0; a < Z_DIM; ++a) expect_near(e1[a], answers->embedded[Z_DIM * k + a], 1e-5);
  }
  /* Queries do not change the agent. */
  {
    DstAnswers *again = (DstAnswers *)malloc(sizeof *again);
    assert_non_null(again);
    dst_answers(again, agent);
    assert_memory_equal(again, answers, sizeof *again);
    free(again);
  }
  free(answers);
  mofb_agent_destroy(agent);
}

/* agent.h: mofb_agent_embed returns vectors on the sphere of radius sqrt(z_dim). */
static void test_embed_norm(void **state) {
  mofb_agent *agent = make_trained_dst_agent(4, 300);
  double obs[2 * DST_CELLS], e[DST_CELLS * Z_DIM];
  double worst = 0.0;
  int k;
  (void)state;
  dst_cells(obs);
  expect_ok(mofb_agent_embed(e, ARRAY_LEN(e), agent, obs, ARRAY_LEN(obs), DST_CELLS));
  for (k = 0; k < DST_CELLS; ++k) {
    const double error = fabs(norm_of(&e[Z_DIM * k], Z_DIM) - sqrt((double)Z_DIM));
    if (error > worst) worst = error;
  }
  mofb_agent_destroy(agent);
  if (worst > 1e-9) print_error("largest |norm - sqrt(z_dim)| over the grid: %.3g\n", worst);
  for (k = 0; k < DST_CELLS; ++k) {
    expect_near(norm_of(&e[Z_DIM * k], Z_DIM), sqrt((double)Z_DIM), 1e-9);
  }
}

/* --- Reward inference -------------------------------------------------------------------- */

typedef struct {
  int mode; /* 0: -1 everywhere, 1: fail with code 42 at call 3, 2: NaN at call 2, 3: +inf */
  size_t calls;
  size_t bad_len;
} RewardState;

static int reward_cb(double *reward_out, const double *next_obs, size_t obs_len, void *user_data) {
  RewardState *s = (RewardState *)user_data;
  if (obs_len != 2 || next_obs == NULL) s->bad_len++;
  s->calls++;
  *reward_out = -1.0;
  if (s->mode == 1 && s->calls == 3) return 42;
  if (s->mode == 2 && s->calls == 2) *reward_out = NAN;
  if (s->mode == 3) *reward_out = INFINITY;
  return 0;
}

static void test_reward_latent(void **state) {
  mofb_agent *agent = make_trained_dst_agent(8, 300);
  mofb_env *env = make_env("dst-convex");
  mofb_agent *fresh = make_agent(env, MOFB_ENCODING_ONE_HOT, 0);
  double z[Z_DIM + 1], z2[Z_DIM], z3[Z_DIM];
  double w[2] = {1, 0}, w_scaled[2] = {3, 0}, w_neg[2] = {-1, 0}, w_time[2] = {0, 1};
  double w_zero[2] = {0, 0}, w_nan[2] = {NAN, 1}, w_inf[2] = {1, INFINITY};
  RewardState rs;
  int c;
  (void)state;

  expect_error(mofb_agent_reward_latent(z, Z_DIM, NULL, w, 2), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_reward_latent(NULL, Z_DIM, agent, w, 2), MOFB_EINVAL, "z_out");
  expect_error(mofb_agent_reward_latent(z, Z_DIM - 1, agent, w, 2), MOFB_ERANGE, "z_len");
  expect_error(mofb_agent_reward_latent(z, Z_DIM + 1, agent, w, 2), MOFB_ERANGE, "z_len");
  expect_error(mofb_agent_reward_latent(z, Z_DIM, agent, NULL, 2), MOFB_EINVAL, "weights");
  expect_error(mofb_agent_reward_latent(z, Z_DIM, agent, w, 1), MOFB_ERANGE, "num_weights");
  expect_error(mofb_agent_reward_latent(z, Z_DIM, agent, w, 3), MOFB_ERANGE, "num_weights");
  expect_error(mofb_agent_reward_latent(z, Z_DIM, agent, w_nan, 2), MOFB_EINVAL, "weights[0]");
  expect_error(mofb_agent_reward_latent(z, Z_DIM, agent, w_inf, 2), MOFB_EINVAL, "weights[1]");
  /* Zero weights: the reward is zero everywhere, its latent undefined. */
  expect_error(mofb_agent_reward_latent(z, Z_DIM, agent, w_zero, 2), MOFB_EINVAL, "zero");
  /* An agent without transitions cannot infer anything. */
  expect_error(mofb_agent_reward_latent(z, Z_DIM, fresh, w, 2), MOFB_ESTATE, "transitions");

  /* Valid latents have norm sqrt(z_dim); scaling the weights does not change them,
   * negating them negates the latent. */
  z[Z_DIM] = 1234.5;
  expect_ok(mofb_agent_reward_latent(z, Z_DIM, agent, w, 2));
  expect_double_eq(z[Z_DIM], 1234.5);
  expect_near(norm_of(z, Z_DIM), sqrt((double)Z_DIM), 1e-9);
  expect_ok(mofb_agent_reward_latent(z2, Z_DIM, agent, w_scaled, 2));
  for (c = 0; c < Z_DIM; ++c) expect_near(z2[c], z[c], 1e-12);
  expect_ok(mofb_agent_reward_latent(z2, Z_DIM, agent, w_neg, 2));
  for (c = 0; c < Z_DIM; ++c) expect_near(z2[c], -z[c], 1e-12);
  /* DST's second objective is -1 on every step: the same as a callback returning -1. */
  expect_ok(mofb_agent_reward_latent(z2, Z_DIM, agent, w_time, 2));
  expect_near(norm_of(z2, Z_DIM), sqrt((double)Z_DIM), 1e-9);
  memset(&rs, 0, sizeof rs);
  expect_ok(mofb_agent_reward_latent_fn(z3, Z_DIM, agent, reward_cb, &rs));
  assert_int_equal(rs.calls, 300);
  assert_int_equal(rs.bad_len, 0);
  assert_memory_equal(z2, z3, sizeof z2);
  /* The latent is a valid query. */
  {
    const double obs[2] = {0, 0};
    int32_t action = -1;
    expect_ok(mofb_agent_act(&action, 1, agent, obs, 2, z, Z_DIM));
    assert_true(action >= 0 && action < 4);
  }

  /* The function form. */
  expect_error(mofb_agent_reward_latent_fn(z, Z_DIM, NULL, reward_cb, &rs), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_reward_latent_fn(NULL, Z_DIM, agent, reward_cb, &rs), MOFB_EINVAL,
               "z_out");
  expect_error(mofb_agent_reward_latent_fn(z, 3, agent, reward_cb, &rs), MOFB_ERANGE, "z_len");
  expect_error(mofb_agent_reward_latent_fn(z, Z_DIM, agent, NULL, &rs), MOFB_EINVAL, "reward");
  memset(&rs, 0, sizeof rs);
  rs.mode = 1;
  expect_error(mofb_agent_reward_latent_fn(z, Z_DIM, agent, reward_cb, &rs), MOFB_ECALLBACK, "42");
  assert_int_equal(rs.calls, 3);
  memset(&rs, 0, sizeof rs);
  rs.mode = 2;
  expect_error(mofb_agent_reward_latent_fn(z, Z_DIM, agent, reward_cb, &rs), MOFB_ECALLBACK,
               "non-finite");
  memset(&rs, 0, sizeof rs);
  rs.mode = 3;
  expect_error(mofb_agent_reward_latent_fn(z, Z_DIM, agent, reward_cb, &rs), MOFB_ECALLBACK,
               "non-finite");
  memset(&rs, 0, sizeof rs);
  expect_error(mofb_agent_reward_latent_fn(z, Z_DIM, fresh, reward_cb, &rs), MOFB_ESTATE,
               "transitions");
  mofb_agent_destroy(fresh);
  mofb_env_destroy(env);
  mofb_agent_destroy(agent);
}

/* --- Checkpoints ------------------------------------------------------------------------- */

static void assert_same_params(const mofb_agent *a, const mofb_agent *b) {
  size_t i;
  for (i = 0; i < mofb_agent_param_count(); ++i) {
    mofb_param_info info = MOFB_PARAM_INFO_INIT;
    double va = NAN, vb = NAN;
    expect_ok(mofb_agent_param_info(&info, i));
    expect_ok(mofb_agent_get_param(&va, a, info.name));
    expect_ok(mofb_agent_get_param(&vb, b, info.name));
    expect_double_eq(va, vb);
  }
}

static void assert_same_answers(const mofb_agent *a, const mofb_agent *b) {
  DstAnswers *x = (DstAnswers *)malloc(sizeof *x);
  DstAnswers *y = (DstAnswers *)malloc(sizeof *y);
  assert_non_null(x);
  assert_non_null(y);
  dst_answers(x, a);
  dst_answers(y, b);
  assert_memory_equal(x->actions, y->actions, sizeof x->actions);
  assert_memory_equal(x->q, y->q, sizeof x->q);
  assert_memory_equal(x->embedded, y->embedded, sizeof x->embedded);
  free(x);
  free(y);
}

static void test_checkpoint_round_trip(void **state) {
  mofb_agent *agent = make_trained_dst_agent(21, 400);
  mofb_agent *loaded = SENTINEL_AGENT;
  mofb_agent_info before, after;
  char path[256], path2[256];
  double za[Z_DIM], zb[Z_DIM], w[2] = {1, 0.5};
  unsigned char *bytes_a, *bytes_b;
  size_t size_a = 0, size_b = 0;
  (void)state;
  expect_ok(mofb_agent_set_param(agent, "gamma", 0.75));
  path_in_tmp(path, sizeof path, "round-trip.ckpt");
  expect_ok(mofb_agent_save(agent, path));
  expect_ok(mofb_agent_load(&loaded, path));
  assert_non_null(loaded);
  assert_true(loaded != SENTINEL_AGENT);
  before = info_of(agent);
  after = info_of(loaded);
  assert_memory_equal(&before, &after, sizeof before);
  assert_int_equal(after.env_steps, 400);
  assert_int_equal(after.transitions, 400);
  assert_int_equal(after.seed, 21);
  assert_same_params(agent, loaded);
  assert_same_answers(agent, loaded);
  expect_ok(mofb_agent_reward_latent(za, Z_DIM, agent, w, 2));
  expect_ok(mofb_agent_reward_latent(zb, Z_DIM, loaded, w, 2));
  assert_memory_equal(za, zb, sizeof za);
  /* Saving the loaded agent writes the same bytes (files are deterministic). */
  path_in_tmp(path2, sizeof path2, "round-trip-2.ckpt");
  expect_ok(mofb_agent_save(loaded, path2));
  bytes_a = read_bytes(path, &size_a);
  bytes_b = read_bytes(path2, &size_b);
  assert_int_equal(size_a, size_b);
  assert_memory_equal(bytes_a, bytes_b, size_a);
  free(bytes_a);
  free(bytes_b);
  /* The loaded agent trains further. */
  {
    mofb_env *env = make_env("dst-convex");
    expect_ok(mofb_agent_train(loaded, env, 100, 0, NULL, NULL));
    assert_int_equal(info_of(loaded).env_steps, 500);
    mofb_env_destroy(env);
  }
  mofb_agent_destroy(loaded);
  mofb_agent_destroy(agent);
}

static int reward_first_plus_two(double *reward_out, const double *next_obs, size_t obs_len,
                                 void *user_data) {
  size_t *calls = (size_t *)user_data;
  if (obs_len != 3) return 77;
  ++*calls;
  *reward_out = next_obs[0] + 2.0;
  return 0;
}

static void test_checkpoint_round_trip_offline(void **state) {
  static const double low[3] = {-1, -1, 0}, high[3] = {1, 1, 2};
  mofb_agent *agent = make_spaces_agent(3, 2, low, high, 3, MOFB_ENCODING_SCALED, 5);
  mofb_agent *loaded = NULL;
  const double obs[6] = {0, 0, 0, 0.5, -0.5, 1}, next_obs[6] = {0.5, -0.5, 1, 1, 1, 2};
  const int32_t actions[2] = {1, 0}, terminals[2] = {0, 1};
  mofb_agent_info a, b;
  double qa[4], qb[4], z[2 * Z_DIM];
  size_t calls_a = 0, calls_b = 0;
  double za[Z_DIM], zb[Z_DIM];
  int c;
  char path[256];
  (void)state;
  for (c = 0; c < 2 * Z_DIM; ++c) z[c] = (c % 3) - 1.0;
  expect_ok(mofb_agent_add_transitions(agent, obs, 6, actions, next_obs, 6, terminals, 2));
  expect_ok(mofb_agent_train_offline(agent, 7, 0, NULL, NULL));
  path_in_tmp(path, sizeof path, "offline.ckpt");
  expect_ok(mofb_agent_save(agent, path));
  expect_ok(mofb_agent_load(&loaded, path));
  a = info_of(agent);
  b = info_of(loaded);
  assert_memory_equal(&a, &b, sizeof a);
  assert_int_equal(b.reward_dim, 0);
  assert_int_equal(b.updates, 7);
  assert_int_equal(b.encoding, MOFB_ENCODING_SCALED);
  expect_ok(mofb_agent_q_values(qa, 4, agent, obs, 6, z, 2 * Z_DIM, 2));
  expect_ok(mofb_agent_q_values(qb, 4, loaded, obs, 6, z, 2 * Z_DIM, 2));
  assert_memory_equal(qa, qb, sizeof qa);
  /* The saved transitions come back: the same reward gives the same latent. */
  expect_ok(mofb_agent_reward_latent_fn(za, Z_DIM, agent, reward_first_plus_two, &calls_a));
  expect_ok(mofb_agent_reward_latent_fn(zb, Z_DIM, loaded, reward_first_plus_two, &calls_b));
  assert_int_equal(calls_a, 2);
  assert_int_equal(calls_b, 2);
  assert_memory_equal(za, zb, sizeof za);
  mofb_agent_destroy(loaded);
  mofb_agent_destroy(agent);
}

static void test_checkpoint_save_errors(void **state) {
  mofb_agent *agent = make_dst_spaces_agent(0);
  char missing[256], keep[256], sub[256], good[256];
  unsigned char *bytes;
  size_t size = 0;
  static const char keep_text[] = "unrelated file\n";
  (void)state;
  path_in_tmp(missing, sizeof missing, "no-such-dir/agent.ckpt");
  path_in_tmp(keep, sizeof keep, "keep.txt");
  path_in_tmp(sub, sizeof sub, "a-directory");
  write_bytes(keep, keep_text, sizeof keep_text - 1);
  assert_int_equal(mkdir(sub, 0755), 0);

  expect_error(mofb_agent_save(NULL, missing), MOFB_EINVAL, "agent");
  expect_error(mofb_agent_save(agent, NULL), MOFB_EINVAL, "path");
  expect_error(mofb_agent_save(agent, missing), MOFB_EIO, missing);
  expect_error(mofb_agent_save(agent, ""), MOFB_EINVAL, "path");
  /* A path naming a directory. */
  {
    char slash[300];
    snprintf(slash, sizeof slash, "%s/", sub);
    expect_error(mofb_agent_save(agent, slash), MOFB_EINVAL, sub);
  }
  expect_error(mofb_agent_save(agent, sub), MOFB_EIO, sub);
  /* Failed saves leave the directory as it was: the unrelated file intact, no temporaries. */
  bytes = read_bytes(keep, &size);
  assert_int_equal(size, sizeof keep_text - 1);
  assert_memory_equal(bytes, keep_text, size);
  free(bytes);
  assert_int_equal(count_entries_containing(".tmp."), 0);
  /* And a good save works. */
  path_in_tmp(good, sizeof good, "good.ckpt");
  expect_ok(mofb_agent_save(agent, good));
  assert_int_equal(count_entries_containing(".tmp."), 0);
  mofb_agent_destroy(agent);
}

static void test_checkpoint_load_errors(void **state) {
  mofb_agent *agent = make_trained_dst_agent(9, 200);
  mofb_agent *out = SENTINEL_AGENT;
  char real[256], path[256];
  unsigned char *bytes;
  size_t size = 0;
  static const char text[] = "This is a text file, not a checkpoint.\nSecond line.\n";
  (void)state;
  path_in_tmp(real, sizeof real, "real.ckpt");
  expect_ok(mofb_agent_save(agent, real));
  bytes = read_bytes(real, &size);
  assert_true(size > 1000);

  expect_error(mofb_agent_load(NULL, real), MOFB_EINVAL, "out");
  expect_error(mofb_agent_load(&out, NULL), MOFB_EINVAL, "path");
  assert_null(out);

  path_in_tmp(path, sizeof path, "does-not-exist.ckpt");
  out = SENTINEL_AGENT;
  expect_error(mofb_agent_load(&out, path), MOFB_EIO, path);
  assert_null(out);

  path_in_tmp(path, sizeof path, "empty.ckpt");
  write_bytes(path, "", 0);
  out = SENTINEL_AGENT;
  expect_error(mofb_agent_load(&out, path), MOFB_EIO, path);
  assert_null(out);

  path_in_tmp(path, sizeof path, "half.ckpt");
  write_bytes(path, bytes, size / 2);
  out = SENTINEL_AGENT;
  expect_error(mofb_agent_load(&out, path), MOFB_EIO, path);
  assert_null(out);

  path_in_tmp(path, sizeof path, "all-but-one.ckpt");
  write_bytes(path, bytes, size - 1);
  out = SENTINEL_AGENT;
  expect_error(mofb_agent_load(&out, path), MOFB_EIO, path);
  assert_null(out);

  path_in_tmp(path, sizeof path, "flipped-middle.ckpt");
  bytes[size / 2] ^= 0x01;
  write_bytes(path, bytes, size);
  bytes[size / 2] ^= 0x01;
  out = SENTINEL_AGENT;
  expect_error(mofb_agent_load(&out, path), MOFB_EIO, path);
  assert_null(out);

  path_in_tmp(path, sizeof path, "flipped-last.ckpt");
  bytes[size - 1] ^= 0x80;
  write_bytes(path, bytes, size);
  bytes[size - 1] ^= 0x80;
  out = SENTINEL_AGENT;
  expect_error(mofb_agent_load(&out, path), MOFB_EIO, path);
  assert_null(out);

  path_in_tmp(path, sizeof path, "flipped-header.ckpt");
  bytes[40] ^= 0x01;
  write_bytes(path, bytes, size);
  bytes[40] ^= 0x01;
  out = SENTINEL_AGENT;
  expect_error(mofb_agent_load(&out, path), MOFB_EIO, path);
  assert_null(out);

  path_in_tmp(path, sizeof path, "text.ckpt");
  write_bytes(path, text, sizeof text - 1);
  out = SENTINEL_AGENT;
  expect_error(mofb_agent_load(&out, path), MOFB_EIO, path);
  assert_null(out);

  out = SENTINEL_AGENT;
  expect_error(mofb_agent_load(&out, g_tmpdir), MOFB_EIO, g_tmpdir);
  assert_null(out);

  /* The untouched bytes still load. */
  path_in_tmp(path, sizeof path, "copy.ckpt");
  write_bytes(path, bytes, size);
  expect_ok(mofb_agent_load(&out, path));
  assert_non_null(out);
  assert_int_equal(info_of(out).env_steps, 200);
  mofb_agent_destroy(out);
  free(bytes);
  mofb_agent_destroy(agent);
}

static void test_checkpoint_overwrite(void **state) {
  mofb_agent *first = make_trained_dst_agent(31, 150);
  mofb_agent *second = make_trained_dst_agent(32, 250);
  mofb_agent *loaded = NULL;
  char path[256], missing[256];
  unsigned char *before, *after;
  size_t size_before = 0, size_after = 0;
  (void)state;
  path_in_tmp(path, sizeof path, "overwrite.ckpt");
  path_in_tmp(missing, sizeof missing, "missing-dir/overwrite.ckpt");
  expect_ok(mofb_agent_save(first, path));
  before = read_bytes(path, &size_before);
  /* A failed save elsewhere leaves the existing file untouched. */
  expect_error(mofb_agent_save(second, missing), MOFB_EIO, missing);
  after = read_bytes(path, &size_after);
  assert_int_equal(size_before, size_after);
  assert_memory_equal(before, after, size_before);
  free(after);
  /* Saving over the file replaces it. */
  expect_ok(mofb_agent_save(second, path));
  assert_int_equal(count_entries_containing(".tmp."), 0);
  expect_ok(mofb_agent_load(&loaded, path));
  assert_int_equal(info_of(loaded).seed, 32);
  assert_int_equal(info_of(loaded).env_steps, 250);
  assert_same_answers(second, loaded);
  mofb_agent_destroy(loaded);
  after = read_bytes(path, &size_after);
  assert_true(size_after != size_before || memcmp(before, after, size_before) != 0);
  free(after);
  free(before);
  /* And back again. */
  expect_ok(mofb_agent_save(first, path));
  expect_ok(mofb_agent_load(&loaded, path));
  assert_int_equal(info_of(loaded).seed, 31);
  assert_same_answers(first, loaded);
  assert_int_equal(count_entries_containing(".tmp."), 0);
  mofb_agent_destroy(loaded);
  mofb_agent_destroy(second);
  mofb_agent_destroy(first);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_options_init),
      cmocka_unit_test(test_options_struct_size),
      cmocka_unit_test(test_create_defaults),
      cmocka_unit_test(test_create_bad_arguments),
      cmocka_unit_test(test_create_for_spaces_bad_arguments),
      cmocka_unit_test(test_create_one_hot_on_unbounded_env),
      cmocka_unit_test(test_destroy_null),
      cmocka_unit_test(test_set_threads),
      cmocka_unit_test(test_get_info),
      cmocka_unit_test(test_param_info),
      cmocka_unit_test(test_param_get_set_errors),
      cmocka_unit_test(test_param_every_bound),
      cmocka_unit_test(test_replay_capacity),
      cmocka_unit_test(test_train_bad_arguments),
      cmocka_unit_test(test_train_rejects_env_outside_one_hot_layout),
      cmocka_unit_test(test_train_fresh_env_after_destroy),
      cmocka_unit_test(test_progress_cancel_online),
      cmocka_unit_test(test_progress_reports),
      cmocka_unit_test(test_train_two_chunks),
      cmocka_unit_test(test_train_offline_errors),
      cmocka_unit_test(test_add_transitions_errors),
      cmocka_unit_test(test_add_transitions_raw_and_scaled),
      cmocka_unit_test(test_reward_free_into_online_agent),
      cmocka_unit_test(test_offline_training_from_dst_dataset),
      cmocka_unit_test(test_query_errors),
      cmocka_unit_test(test_query_shapes_and_argmax),
      cmocka_unit_test(test_embed_norm),
      cmocka_unit_test(test_reward_latent),
      cmocka_unit_test(test_checkpoint_round_trip),
      cmocka_unit_test(test_checkpoint_round_trip_offline),
      cmocka_unit_test(test_checkpoint_save_errors),
      cmocka_unit_test(test_checkpoint_load_errors),
      cmocka_unit_test(test_checkpoint_overwrite),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
