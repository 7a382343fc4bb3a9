/* The environment API (env.h) with the built-in environments: argument validation, versioned
 * structs, episodes, batches and reference fronts. */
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

/* A non-NULL pointer that must be overwritten with NULL by a failing call. */
#define SENTINEL_ENV ((mofb_env *)(uintptr_t)0x1)
#define SENTINEL_STR ((const char *)(uintptr_t)0x1)

/* tests/data/refdata/dst.json, treasure (10, 9) "example_shortest_action_sequence": the
 * shortest path to the deepest treasure. */
static const int32_t kPathTo124[19] = {3, 1, 3, 1, 3, 1, 3, 3, 3, 1, 1, 1, 3, 3, 1, 1, 3, 1, 1};
static const int kMoveRow[4] = {-1, 1, 0, 0};
static const int kMoveCol[4] = {0, 0, -1, 1};

static const double kConcaveFront[10][2] = {{1, -1},  {2, -3},   {3, -5},   {5, -7},   {8, -8},
                                            {16, -9}, {24, -13}, {50, -14}, {74, -17}, {124, -19}};
static const double kConvexFront[10][2] = {{0.7, -1},   {8.2, -3},  {11.5, -5},  {14.0, -7},
                                           {15.1, -8},  {16.1, -9}, {19.6, -13}, {20.3, -14},
                                           {22.4, -17}, {23.7, -19}};
/* dst.json "pareto_front_gamma_0.99_derived" for the concave map. */
static const double kConcaveFront099[10][2] = {{1.0, -1.0},
                                               {1.9602, -2.9701},
                                               {2.88178803, -4.90099501},
                                               {4.707400747005, -6.793465209301},
                                               {7.456522783256, -7.725530557208},
                                               {14.763915110847, -8.648275251636},
                                               {21.273236921187, -12.247897700103},
                                               {43.876051149948, -13.125418723102},
                                               {63.007875061021, -15.705680661607},
                                               {103.479706419811, -17.383137616441}};

/* fruit_tree.json: leaves 0, 5 and 63 of depth 6. */
static const double kFtn6Leaf0[6] = {0.26745039, 3.54435815, 4.39088762,
                                     0.5898826,  7.7984232,  2.63110921};
static const double kFtn6Leaf5[6] = {2.42167773, 3.34415377, 6.35216354,
                                     0.03806333, 0.66323198, 6.49313525};
static const double kFtn6Leaf63[6] = {4.72502594, 5.38532887, 5.40386645,
                                      1.57883722, 0.24912224, 4.11288237};

/* The non-dominated set of ftn-6's leaves projected on (Fats, Vitamins), in leaf order. */
static const double kFtn6FatsVitamins[10][2] = {{7.9499714, 3.6379799},   {2.79799651, 7.20950623},
                                                {3.9988045, 6.9335196},   {9.17490044, 2.28211094},
                                                {4.87857435, 6.41971655}, {0.72667245, 9.06686254},
                                                {3.84351994, 7.19938601}, {5.27541783, 5.03273808},
                                                {6.72110624, 4.75666122}, {2.28343938, 8.50777354}};

static mofb_env *make_env_opts(const char *id, const mofb_env_options *opts) {
  mofb_env *env = SENTINEL_ENV;
  expect_ok(mofb_env_create(&env, id, opts));
  assert_non_null(env);
  assert_true(env != SENTINEL_ENV);
  return env;
}

static mofb_env *make_env(const char *id) { return make_env_opts(id, NULL); }

static uint64_t steps_of(const mofb_env *env) {
  uint64_t n = 0xdeadbeef;
  expect_ok(mofb_env_episode_steps(&n, env));
  return n;
}

static void reset2(mofb_env *env) {
  double obs[2] = {-1, -1};
  expect_ok(mofb_env_reset(obs, 2, env, 0));
}

/* --- Versioned structs --------------------------------------------------------------------- */

/* Compares the bytes of one member of two structs of type T. */
static void assert_member_bytes(const void *a, const void *b, size_t offset, size_t size) {
  assert_memory_equal((const unsigned char *)a + offset, (const unsigned char *)b + offset, size);
}
#define ASSERT_MEMBER_BYTES(a, b, T, member) \
  assert_member_bytes((a), (b), offsetof(T, member), sizeof(((T *)0)->member))

static void test_options_init(void **state) {
  static const mofb_env_options from_macro = MOFB_ENV_OPTIONS_INIT;
  mofb_env_options opts;
  (void)state;
  memset(&opts, 0xA5, sizeof opts);
  expect_ok(mofb_env_options_init(&opts, sizeof opts)); /* (resolves the PLT entry) */
  memset(&opts, 0xA5, sizeof opts);
  dirty_stack();
  expect_ok(mofb_env_options_init(&opts, sizeof opts));
  /* mofb_env_options has no padding: the whole struct agrees byte for byte. */
  assert_int_equal(sizeof opts, 3 * sizeof(uint32_t));
  assert_memory_equal(&opts, &from_macro, sizeof opts);
  assert_int_equal(opts.struct_size, sizeof(mofb_env_options));
  assert_int_equal(opts.obs_mode, MOFB_OBS_RAW);
  assert_int_equal(opts.max_steps, 0);

  expect_error(mofb_env_options_init(NULL, sizeof opts), MOFB_EINVAL, "opts");
  expect_error(mofb_env_options_init(&opts, 0), MOFB_EVERSION, "struct_size");
  expect_error(mofb_env_options_init(&opts, sizeof opts - 1), MOFB_EVERSION, "struct_size");
  expect_error(mofb_env_options_init(&opts, 4), MOFB_EVERSION, "struct_size");
  expect_error(mofb_env_options_init(&opts, sizeof opts + 4), MOFB_EVERSION, "struct_size");
  expect_error(mofb_env_options_init(&opts, (size_t)-1), MOFB_EVERSION, "struct_size");
}

static void test_spec_init(void **state) {
  static const mofb_env_spec from_macro = MOFB_ENV_SPEC_INIT;
  mofb_env_spec spec;
  (void)state;
  memset(&spec, 0xA5, sizeof spec);
  spec.obs_dim = 77;
  spec.name = "garbage";
  expect_ok(mofb_env_spec_init(&spec, sizeof spec));
  /* Every member agrees byte for byte. (The padding after max_steps is not compared here:
   * see test_init_padding_bytes.) */
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, struct_size);
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, obs_dim);
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, num_actions);
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, reward_dim);
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, max_steps);
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, name);
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, objective_names);
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, action_dim);
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, action_low);
  ASSERT_MEMBER_BYTES(&spec, &from_macro, mofb_env_spec, action_high);
  assert_int_equal(spec.struct_size, sizeof(mofb_env_spec));
  assert_int_equal(spec.action_dim, 0);
  assert_null(spec.action_low);
  assert_int_equal(spec.obs_dim, 0);
  assert_null(spec.name);
  assert_null(spec.objective_names);

  expect_error(mofb_env_spec_init(NULL, sizeof spec), MOFB_EINVAL, "spec");
  expect_error(mofb_env_spec_init(&spec, 0), MOFB_EVERSION, "struct_size");
  /* One byte short of the 1.0 size (the bounds came in 1.1). */
  expect_error(mofb_env_spec_init(&spec, offsetof(mofb_env_spec, obs_low) - 1), MOFB_EVERSION,
               "struct_size");
  expect_error(mofb_env_spec_init(&spec, sizeof spec + 8), MOFB_EVERSION, "struct_size");
}

static void test_callbacks_init(void **state) {
  static const mofb_env_callbacks from_macro = MOFB_ENV_CALLBACKS_INIT;
  mofb_env_callbacks callbacks;
  (void)state;
  memset(&callbacks, 0xA5, sizeof callbacks);
  callbacks.destroy = free;
  expect_ok(mofb_env_callbacks_init(&callbacks, sizeof callbacks));
  ASSERT_MEMBER_BYTES(&callbacks, &from_macro, mofb_env_callbacks, struct_size);
  ASSERT_MEMBER_BYTES(&callbacks, &from_macro, mofb_env_callbacks, reset);
  ASSERT_MEMBER_BYTES(&callbacks, &from_macro, mofb_env_callbacks, step);
  ASSERT_MEMBER_BYTES(&callbacks, &from_macro, mofb_env_callbacks, clone);
  ASSERT_MEMBER_BYTES(&callbacks, &from_macro, mofb_env_callbacks, destroy);
  ASSERT_MEMBER_BYTES(&callbacks, &from_macro, mofb_env_callbacks, step_continuous);
  ASSERT_MEMBER_BYTES(&callbacks, &from_macro, mofb_env_callbacks, step_batch_continuous);
  assert_int_equal(callbacks.struct_size, sizeof(mofb_env_callbacks));
  assert_null(callbacks.step_continuous);
  assert_null(callbacks.reset);
  assert_null(callbacks.step);
  assert_null(callbacks.clone);
  assert_null(callbacks.destroy);

  expect_error(mofb_env_callbacks_init(NULL, sizeof callbacks), MOFB_EINVAL, "callbacks");
  expect_error(mofb_env_callbacks_init(&callbacks, 0), MOFB_EVERSION, "struct_size");
  /* One byte short of the 1.0 size (the batched callbacks came in 1.1). */
  expect_error(mofb_env_callbacks_init(&callbacks, offsetof(mofb_env_callbacks, step_batch) - 1),
               MOFB_EVERSION, "struct_size");
  expect_error(mofb_env_callbacks_init(&callbacks, sizeof callbacks + 8), MOFB_EVERSION,
               "struct_size");
}

/* The whole of each struct, padding included, against a static MOFB_*_INIT instance (whose
 * padding is zero), after dirtying the stack: the library must not copy uninitialised padding
 * (spec bytes 20..23, callbacks bytes 4..7 on LP64) into the caller's struct. */
static void test_init_padding_bytes(void **state) {
  static const mofb_env_options options_macro = MOFB_ENV_OPTIONS_INIT;
  static const mofb_env_spec spec_macro = MOFB_ENV_SPEC_INIT;
  static const mofb_env_callbacks callbacks_macro = MOFB_ENV_CALLBACKS_INIT;
  mofb_env_options options;
  mofb_env_spec spec;
  mofb_env_callbacks callbacks;
  (void)state;
  memset(&options, 0, sizeof options);
  memset(&spec, 0, sizeof spec);
  memset(&callbacks, 0, sizeof callbacks);
  expect_ok(mofb_env_spec_init(&spec, sizeof spec));
  expect_ok(mofb_env_callbacks_init(&callbacks, sizeof callbacks));
  dirty_stack();
  expect_ok(mofb_env_options_init(&options, sizeof options));
  dirty_stack();
  expect_ok(mofb_env_spec_init(&spec, sizeof spec));
  dirty_stack();
  expect_ok(mofb_env_callbacks_init(&callbacks, sizeof callbacks));
  assert_memory_equal(&options, &options_macro, sizeof options);
  assert_memory_equal(&spec, &spec_macro, sizeof spec);
  assert_memory_equal(&callbacks, &callbacks_macro, sizeof callbacks);
  /* mofb_env_get_spec must not leak padding either. */
  {
    mofb_env *env = make_env("dst-convex");
    mofb_env_spec got;
    static const unsigned char zeros[sizeof(mofb_env_spec)] = {0};
    const size_t pad = offsetof(mofb_env_spec, max_steps) + sizeof(uint32_t);
    memset(&got, 0, sizeof got);
    got.struct_size = sizeof got;
    dirty_stack();
    expect_ok(mofb_env_get_spec(&got, env));
    const size_t pad_1_2 = offsetof(mofb_env_spec, action_dim) + sizeof(uint32_t);
    /* The bytes between max_steps and name, and between action_dim and action_low (if any),
     * must still be zero. */
    if (offsetof(mofb_env_spec, name) > pad) {
      assert_memory_equal((const unsigned char *)&got + pad, zeros,
                          offsetof(mofb_env_spec, name) - pad);
    }
    if (offsetof(mofb_env_spec, action_low) > pad_1_2) {
      assert_memory_equal((const unsigned char *)&got + pad_1_2, zeros,
                          offsetof(mofb_env_spec, action_low) - pad_1_2);
    }
    mofb_env_destroy(env);
  }
}

/* --- Built-in ids and creation ------------------------------------------------------------- */

static void test_builtin_ids(void **state) {
  static const char *const expected[] = {"dst-convex",     "dst-concave",
                                         "dst-mirrored",   "ftn-5",
                                         "ftn-6",          "ftn-7",
                                         "four-room",      "resource-gathering",
                                         "mo-mountaincar", "minecart-deterministic"};
  const char *id = SENTINEL_STR;
  size_t i;
  (void)state;
  assert_int_equal(mofb_env_builtin_count(), ARRAY_LEN(expected));
  for (i = 0; i < ARRAY_LEN(expected); ++i) {
    mofb_env *env;
    mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
    id = NULL;
    expect_ok(mofb_env_builtin_id(&id, i));
    assert_non_null(id);
    assert_string_equal(id, expected[i]);
    env = make_env(id);
    expect_ok(mofb_env_get_spec(&spec, env));
    assert_string_equal(spec.name, expected[i]);
    mofb_env_destroy(env);
  }
  /* The _all pair: the same ids first, then those with continuous actions. */
  assert_int_equal(mofb_env_builtin_count_all(), ARRAY_LEN(expected) + 1);
  for (i = 0; i < ARRAY_LEN(expected); ++i) {
    expect_ok(mofb_env_builtin_id_all(&id, i));
    assert_string_equal(id, expected[i]);
  }
  expect_ok(mofb_env_builtin_id_all(&id, ARRAY_LEN(expected)));
  assert_string_equal(id, "mo-mountaincarcontinuous");
  id = SENTINEL_STR;
  expect_error(mofb_env_builtin_id(&id, ARRAY_LEN(expected)), MOFB_ERANGE, "index");
  assert_null(id);
  id = SENTINEL_STR;
  expect_error(mofb_env_builtin_id(&id, (size_t)-1), MOFB_ERANGE, "index");
  assert_null(id);
  expect_error(mofb_env_builtin_id(NULL, 0), MOFB_EINVAL, "out");
}

static void test_create_bad_arguments(void **state) {
  mofb_env *env = SENTINEL_ENV;
  mofb_env_options opts = MOFB_ENV_OPTIONS_INIT;
  (void)state;
  expect_error(mofb_env_create(NULL, "dst-convex", NULL), MOFB_EINVAL, "out");
  expect_error(mofb_env_create(&env, NULL, NULL), MOFB_EINVAL, "id");
  assert_null(env);

  env = SENTINEL_ENV;
  expect_error(mofb_env_create(&env, "no-such-env", NULL), MOFB_ENOTFOUND, "no-such-env");
  assert_null(env);
  env = SENTINEL_ENV;
  expect_error(mofb_env_create(&env, "", NULL), MOFB_ENOTFOUND, "unknown environment id");
  assert_null(env);
  env = SENTINEL_ENV;
  expect_error(mofb_env_create(&env, "DST-CONVEX", NULL), MOFB_ENOTFOUND, "DST-CONVEX");
  assert_null(env);
  expect_error(mofb_env_create(&env, "ftn-8", NULL), MOFB_ENOTFOUND, "ftn-8");
  expect_error(mofb_env_create(&env, "ftn-4", NULL), MOFB_ENOTFOUND, "ftn-4");
  expect_error(mofb_env_create(&env, "dst-convex ", NULL), MOFB_ENOTFOUND, "dst-convex");
  expect_error(mofb_env_create(&env, "deep-sea-treasure-v1", NULL), MOFB_ENOTFOUND,
               "deep-sea-treasure-v1");
  expect_error(mofb_env_create(&env, "fruit-tree-v1", NULL), MOFB_ENOTFOUND, "fruit-tree-v1");
  expect_error(mofb_env_create(&env, "DeepSeaTreasure-v0", NULL), MOFB_ENOTFOUND,
               "DeepSeaTreasure-v0");
  assert_null(env);

  /* Bad options. */
  opts.obs_mode = 2;
  env = SENTINEL_ENV;
  expect_error(mofb_env_create(&env, "dst-convex", &opts), MOFB_EINVAL, "obs_mode");
  assert_null(env);
  opts.obs_mode = -1;
  expect_error(mofb_env_create(&env, "ftn-6", &opts), MOFB_EINVAL, "obs_mode");
  opts.obs_mode = 0x7fffffff;
  expect_error(mofb_env_create(&env, "ftn-6", &opts), MOFB_EINVAL, "obs_mode");
  assert_null(env);

  opts.obs_mode = MOFB_OBS_RAW;
  opts.struct_size = 0;
  expect_error(mofb_env_create(&env, "dst-convex", &opts), MOFB_EVERSION, "struct_size");
  opts.struct_size = sizeof opts - 1;
  expect_error(mofb_env_create(&env, "dst-convex", &opts), MOFB_EVERSION, "struct_size");
  opts.struct_size = 8;
  expect_error(mofb_env_create(&env, "dst-convex", &opts), MOFB_EVERSION, "struct_size");
  assert_null(env);

  /* An unknown id with otherwise fine options still reports the id. */
  opts.struct_size = sizeof opts;
  expect_error(mofb_env_create(&env, "nope", &opts), MOFB_ENOTFOUND, "nope");
}

/* A caller compiled against a newer header: bigger struct, unknown tail. */
typedef struct {
  mofb_env_options base;
  uint32_t future[3];
} FutureOptions;

static void test_create_options_struct_size(void **state) {
  FutureOptions big;
  mofb_env *env;
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  (void)state;
  memset(&big, 0, sizeof big);
  big.base.struct_size = sizeof big;
  big.base.obs_mode = MOFB_OBS_RAW;
  big.base.max_steps = 7;
  env = make_env_opts("dst-convex", &big.base);
  expect_ok(mofb_env_get_spec(&spec, env));
  assert_int_equal(spec.max_steps, 7);
  mofb_env_destroy(env);

  big.future[2] = 1;
  env = SENTINEL_ENV;
  expect_error(mofb_env_create(&env, "dst-convex", &big.base), MOFB_EVERSION, "struct_size");
  assert_null(env);
  big.future[2] = 0;
  big.future[0] = 0x80000000u;
  expect_error(mofb_env_create(&env, "dst-convex", &big.base), MOFB_EVERSION, "unknown fields");
  big.future[0] = 0;

  /* struct_size larger by one byte, that byte zero: accepted. */
  big.base.struct_size = sizeof(mofb_env_options) + 1;
  env = make_env_opts("ftn-5", &big.base);
  mofb_env_destroy(env);
  /* ... and non-zero: refused. */
  memset(&big.future[0], 0x01, 1);
  expect_error(mofb_env_create(&env, "ftn-5", &big.base), MOFB_EVERSION, "struct_size");
  assert_null(env);
}

static void test_create_aliases(void **state) {
  static const struct {
    const char *alias;
    const char *canonical;
    uint32_t reward_dim;
  } aliases[] = {
      {"deep-sea-treasure-v0", "dst-convex", 2},
      {"deep-sea-treasure-concave-v0", "dst-concave", 2},
      {"deep-sea-treasure-mirrored-v0", "dst-mirrored", 2},
      {"fruit-tree-v0", "ftn-6", 6},
      {"four-room-v0", "four-room", 3},
      {"resource-gathering-v0", "resource-gathering", 3},
      {"mo-mountaincar-v0", "mo-mountaincar", 3},
      {"minecart-deterministic-v0", "minecart-deterministic", 3},
  };
  size_t i;
  (void)state;
  for (i = 0; i < ARRAY_LEN(aliases); ++i) {
    mofb_env *env = make_env(aliases[i].alias);
    mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
    expect_ok(mofb_env_get_spec(&spec, env));
    assert_string_equal(spec.name, aliases[i].canonical);
    assert_int_equal(spec.reward_dim, aliases[i].reward_dim);
    mofb_env_destroy(env);
  }
}

/* Procedural mazes: a family of ids parsed on creation. Malformed ids, parameters out of range
 * and seeds that cannot produce a maze each fail with a message naming the parameter, and the
 * same id always gives the same maze (and front). */
static void test_maze_ids(void **state) {
  static const struct {
    const char *id;
    mofb_status status;
    const char *needle;
  } bad[] = {
      {"maze-16x16-k3", MOFB_EINVAL, "s (seed) is missing"},
      {"maze-16x16-k9-s1", MOFB_ERANGE, "k (objectives) must be in [2, 6]"},
      {"maze-200x16-k3-s1", MOFB_ERANGE, "rows must be in [3, 128]"},
      {"maze-16x16-k3-w90-s1", MOFB_ERANGE, "w (wall percent)"},
      {"maze-16by16-k3-s1", MOFB_EINVAL, "size"},
      {"maze-3x3-k2-n8-s0", MOFB_EINVAL, "seed 0 cannot produce"},
      {"mazes-16x16-k3-s1", MOFB_ENOTFOUND, "unknown environment id"},
  };
  size_t i, n1 = 0, n2 = 0;
  mofb_env *env = SENTINEL_ENV;
  mofb_env *again;
  double first[64], second[64];
  (void)state;
  for (i = 0; i < ARRAY_LEN(bad); ++i) {
    env = SENTINEL_ENV;
    expect_error(mofb_env_create(&env, bad[i].id, NULL), bad[i].status, bad[i].needle);
    assert_null(env);
  }
  env = make_env("maze-12x10-k2-n6-s3");
  again = make_env("maze-12x10-k2-n6-s3");
  expect_ok(mofb_env_reference_front(first, ARRAY_LEN(first), &n1, env, 0.99, NULL, 0, 0));
  expect_ok(mofb_env_reference_front(second, ARRAY_LEN(second), &n2, again, 0.99, NULL, 0, 0));
  assert_true(n1 >= 1 && n1 <= 6);
  assert_int_equal(n1, n2);
  assert_memory_equal(first, second, n1 * 2 * sizeof(double));
  mofb_env_destroy(env);
  mofb_env_destroy(again);
}

static void test_destroy_null(void **state) {
  (void)state;
  mofb_env_destroy(NULL);
  mofb_env_destroy(NULL);
}

/* --- Description --------------------------------------------------------------------------- */

static void check_spec(const char *id, uint32_t obs_dim, uint32_t num_actions, uint32_t reward_dim,
                       uint32_t max_steps, const char *const *names) {
  mofb_env *env = make_env(id);
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  uint32_t i;
  expect_ok(mofb_env_get_spec(&spec, env));
  assert_int_equal(spec.struct_size, sizeof spec);
  assert_int_equal(spec.obs_dim, obs_dim);
  assert_int_equal(spec.num_actions, num_actions);
  assert_int_equal(spec.reward_dim, reward_dim);
  assert_int_equal(spec.max_steps, max_steps);
  assert_string_equal(spec.name, id);
  assert_non_null(spec.objective_names);
  for (i = 0; i < reward_dim; ++i) {
    const char *name = NULL;
    expect_ok(mofb_env_objective_name(&name, env, i));
    assert_string_equal(name, names[i]);
    assert_string_equal(spec.objective_names[i], names[i]);
    /* Both are borrowed from the environment: the same storage. */
    assert_ptr_equal(spec.objective_names[i], name);
  }
  mofb_env_destroy(env);
}

static void test_get_spec_values(void **state) {
  static const char *const dst_names[] = {"treasure", "time"};
  static const char *const ftn_names[] = {"Protein",  "Carbs",    "Fats",
                                          "Vitamins", "Minerals", "Water"};
  static const char *const four_room_names[] = {"blue_square", "green_triangle", "red_circle"};
  static const char *const maze_names[] = {"treasure_1", "treasure_2", "time"};
  static const char *const resource_names[] = {"enemy", "gold", "gem"};
  static const char *const mountain_car_names[] = {"time", "reverse", "forward"};
  static const char *const minecart_names[] = {"ore_1", "ore_2", "fuel"};
  (void)state;
  check_spec("dst-convex", 2, 4, 2, 100, dst_names);
  check_spec("dst-concave", 2, 4, 2, 100, dst_names);
  check_spec("dst-mirrored", 2, 4, 2, 100, dst_names);
  check_spec("ftn-5", 2, 2, 6, 0, ftn_names);
  check_spec("ftn-6", 2, 2, 6, 0, ftn_names);
  check_spec("ftn-7", 2, 2, 6, 0, ftn_names);
  check_spec("four-room", 14, 4, 3, 200, four_room_names);
  check_spec("resource-gathering", 4, 4, 3, 100, resource_names);
  check_spec("mo-mountaincar", 2, 3, 3, 200, mountain_car_names);
  check_spec("minecart-deterministic", 7, 6, 3, 1000, minecart_names);
  check_spec("maze-16x16-k3-s7", 2, 4, 3, 64, maze_names);
}

typedef struct {
  mofb_env_spec spec;
  unsigned char tail[24];
} FutureSpec;

static void test_get_spec_struct_size(void **state) {
  mofb_env *env = make_env("dst-concave");
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  FutureSpec big;
  size_t i;
  (void)state;

  expect_error(mofb_env_get_spec(NULL, env), MOFB_EINVAL, "out");
  expect_error(mofb_env_get_spec(&spec, NULL), MOFB_EINVAL, "env");
  spec.struct_size = 0;
  expect_error(mofb_env_get_spec(&spec, env), MOFB_EVERSION, "struct_size");
  spec.struct_size = offsetof(mofb_env_spec, obs_low) - 1;
  expect_error(mofb_env_get_spec(&spec, env), MOFB_EVERSION, "struct_size");
  spec.struct_size = 4;
  expect_error(mofb_env_get_spec(&spec, env), MOFB_EVERSION, "MOFB_ENV_SPEC_INIT");
  /* A rejected call wrote nothing. */
  assert_int_equal(spec.struct_size, 4);
  assert_int_equal(spec.obs_dim, 0);
  assert_null(spec.name);

  /* A caller of 1.0 (40 bytes) gets the 1.0 fields; the bounds beyond its struct stay as they
   * were. A 1.1 caller gets them. */
  {
    mofb_env_spec old;
    unsigned char pattern[sizeof old.obs_low];
    memset(&old, 0x5A, sizeof old);
    memset(pattern, 0x5A, sizeof pattern);
    old.struct_size = (uint32_t)offsetof(mofb_env_spec, obs_low);
    expect_ok(mofb_env_get_spec(&old, env));
    assert_int_equal(old.obs_dim, 2);
    assert_string_equal(old.objective_names[0], "treasure");
    assert_memory_equal(&old.obs_low, pattern, sizeof pattern);
  }
  spec.struct_size = sizeof spec;
  expect_ok(mofb_env_get_spec(&spec, env));
  assert_non_null(spec.obs_low);
  assert_true(spec.obs_low[0] == 0.0 && spec.obs_high[0] == 10.0 && spec.reward_low[1] == -1.0);

  /* A bigger caller struct keeps its struct_size and its unknown tail. */
  memset(&big, 0x5A, sizeof big);
  big.spec.struct_size = sizeof big;
  expect_ok(mofb_env_get_spec(&big.spec, env));
  assert_int_equal(big.spec.struct_size, sizeof big);
  assert_int_equal(big.spec.obs_dim, 2);
  assert_int_equal(big.spec.num_actions, 4);
  assert_int_equal(big.spec.reward_dim, 2);
  assert_int_equal(big.spec.max_steps, 100);
  assert_string_equal(big.spec.name, "dst-concave");
  assert_string_equal(big.spec.objective_names[1], "time");
  for (i = 0; i < sizeof big.tail; ++i) assert_int_equal(big.tail[i], 0x5A);

  /* An exact-size struct on the heap (valgrind sees any write past it). */
  {
    mofb_env_spec *heap = (mofb_env_spec *)malloc(sizeof *heap);
    assert_non_null(heap);
    heap->struct_size = sizeof *heap;
    expect_ok(mofb_env_get_spec(heap, env));
    assert_int_equal(heap->struct_size, sizeof *heap);
    assert_int_equal(heap->reward_dim, 2);
    free(heap);
  }
  mofb_env_destroy(env);
}

static void test_objective_name_errors(void **state) {
  mofb_env *env = make_env("dst-convex");
  mofb_env *ftn = make_env("ftn-6");
  const char *name = SENTINEL_STR;
  (void)state;
  expect_error(mofb_env_objective_name(NULL, env, 0), MOFB_EINVAL, "out");
  expect_error(mofb_env_objective_name(&name, NULL, 0), MOFB_EINVAL, "env");
  assert_null(name);
  name = SENTINEL_STR;
  expect_error(mofb_env_objective_name(&name, env, 2), MOFB_ERANGE, "index");
  assert_null(name);
  expect_error(mofb_env_objective_name(&name, env, (size_t)-1), MOFB_ERANGE, "index");
  expect_error(mofb_env_objective_name(&name, ftn, 6), MOFB_ERANGE, "index 6");
  expect_ok(mofb_env_objective_name(&name, ftn, 5));
  assert_string_equal(name, "Water");
  mofb_env_destroy(env);
  mofb_env_destroy(ftn);
}

static void test_bounds(void **state) {
  mofb_env *convex = make_env("dst-convex");
  mofb_env *concave = make_env("dst-concave");
  mofb_env *mirrored = make_env("dst-mirrored");
  mofb_env *ftn6 = make_env("ftn-6");
  mofb_env_options scaled = MOFB_ENV_OPTIONS_INIT;
  mofb_env *convex_scaled, *mirrored_scaled, *ftn_scaled;
  double low[6], high[6];
  int i;
  (void)state;
  scaled.obs_mode = MOFB_OBS_SCALED;
  convex_scaled = make_env_opts("dst-convex", &scaled);
  mirrored_scaled = make_env_opts("dst-mirrored", &scaled);
  ftn_scaled = make_env_opts("ftn-7", &scaled);

  expect_ok(mofb_env_obs_bounds(low, high, 2, convex));
  expect_double_eq(low[0], 0.0);
  expect_double_eq(low[1], 0.0);
  expect_double_eq(high[0], 10.0);
  expect_double_eq(high[1], 10.0);
  expect_ok(mofb_env_obs_bounds(low, high, 2, mirrored));
  expect_double_eq(high[0], 10.0);
  expect_double_eq(high[1], 19.0);
  expect_ok(mofb_env_obs_bounds(low, high, 2, convex_scaled));
  expect_near(high[0], 1.0, 1e-12);
  expect_near(high[1], 1.0, 1e-12);
  expect_ok(mofb_env_obs_bounds(low, high, 2, mirrored_scaled));
  expect_near(high[1], 1.9, 1e-12);
  expect_ok(mofb_env_obs_bounds(low, high, 2, ftn6));
  expect_double_eq(high[0], 6.0);
  expect_double_eq(high[1], 63.0);
  expect_ok(mofb_env_obs_bounds(low, high, 2, ftn_scaled));
  expect_double_eq(high[0], 1.0);
  expect_double_eq(high[1], 1.0);

  expect_ok(mofb_env_reward_bounds(low, high, 2, convex));
  expect_double_eq(low[0], 0.0);
  expect_double_eq(low[1], -1.0);
  expect_double_eq(high[0], 23.7);
  expect_double_eq(high[1], -1.0);
  expect_ok(mofb_env_reward_bounds(low, high, 2, concave));
  expect_double_eq(high[0], 124.0);
  expect_ok(mofb_env_reward_bounds(low, high, 6, ftn6));
  for (i = 0; i < 6; ++i) {
    expect_double_eq(low[i], 0.0);
    expect_double_eq(high[i], 10.0);
  }

  expect_error(mofb_env_obs_bounds(low, high, 2, NULL), MOFB_EINVAL, "env");
  expect_error(mofb_env_obs_bounds(low, high, 1, convex), MOFB_ERANGE, "len");
  expect_error(mofb_env_obs_bounds(low, high, 3, convex), MOFB_ERANGE, "len is 3");
  expect_error(mofb_env_obs_bounds(NULL, NULL, 0, convex), MOFB_ERANGE, "len");
  expect_error(mofb_env_obs_bounds(NULL, high, 2, convex), MOFB_EINVAL, "low_out");
  expect_error(mofb_env_obs_bounds(low, NULL, 2, convex), MOFB_EINVAL, "high_out");
  expect_error(mofb_env_reward_bounds(low, high, 2, NULL), MOFB_EINVAL, "env");
  expect_error(mofb_env_reward_bounds(low, high, 2, ftn6), MOFB_ERANGE, "expected 6");
  expect_error(mofb_env_reward_bounds(low, high, 0, ftn6), MOFB_ERANGE, "len");
  expect_error(mofb_env_reward_bounds(NULL, high, 6, ftn6), MOFB_EINVAL, "low_out");
  expect_error(mofb_env_reward_bounds(low, NULL, 6, ftn6), MOFB_EINVAL, "high_out");

  mofb_env_destroy(convex);
  mofb_env_destroy(concave);
  mofb_env_destroy(mirrored);
  mofb_env_destroy(ftn6);
  mofb_env_destroy(convex_scaled);
  mofb_env_destroy(mirrored_scaled);
  mofb_env_destroy(ftn_scaled);
}

/* --- Episodes ------------------------------------------------------------------------------ */

static void test_reset_errors(void **state) {
  mofb_env *env = make_env("dst-convex");
  double obs[3] = {-1, -1, -1};
  (void)state;
  expect_error(mofb_env_reset(obs, 2, NULL, 0), MOFB_EINVAL, "env");
  expect_error(mofb_env_reset(NULL, 2, env, 0), MOFB_EINVAL, "obs_out");
  expect_error(mofb_env_reset(obs, 1, env, 0), MOFB_ERANGE, "obs_len");
  expect_error(mofb_env_reset(obs, 3, env, 0), MOFB_ERANGE, "obs_len is 3, expected 2");
  expect_error(mofb_env_reset(obs, 0, env, 0), MOFB_ERANGE, "obs_len");
  expect_error(mofb_env_reset(NULL, 0, env, 0), MOFB_ERANGE, "obs_len");
  /* Nothing was written and no episode started. */
  expect_double_eq(obs[0], -1.0);
  assert_int_equal(steps_of(env), 0);
  {
    double o[2], r[2];
    expect_error(mofb_env_step(o, 2, r, 2, NULL, NULL, env, 0), MOFB_ESTATE, "reset");
  }
  expect_ok(mofb_env_reset(obs, 2, env, 123));
  expect_double_eq(obs[0], 0.0);
  expect_double_eq(obs[1], 0.0);
  expect_double_eq(obs[2], -1.0);
  mofb_env_destroy(env);
}

static void test_step_errors(void **state) {
  mofb_env *env = make_env("dst-concave");
  double obs[2], reward[2];
  int32_t terminated = 7, truncated = 7;
  (void)state;
  expect_error(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 0), MOFB_ESTATE,
               "before the first reset");
  assert_int_equal(terminated, 7);
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, NULL, 0), MOFB_EINVAL, "env");
  reset2(env);

  expect_error(mofb_env_step(NULL, 2, reward, 2, NULL, NULL, env, 0), MOFB_EINVAL, "obs_out");
  expect_error(mofb_env_step(obs, 1, reward, 2, NULL, NULL, env, 0), MOFB_ERANGE, "obs_len");
  expect_error(mofb_env_step(obs, 3, reward, 2, NULL, NULL, env, 0), MOFB_ERANGE, "obs_len");
  expect_error(mofb_env_step(obs, 2, NULL, 2, NULL, NULL, env, 0), MOFB_EINVAL, "reward_out");
  expect_error(mofb_env_step(obs, 2, reward, 1, NULL, NULL, env, 0), MOFB_ERANGE, "reward_len");
  expect_error(mofb_env_step(obs, 2, reward, 6, NULL, NULL, env, 0), MOFB_ERANGE,
               "reward_len is 6, expected 2");
  expect_error(mofb_env_step(obs, 2, reward, 0, NULL, NULL, env, 0), MOFB_ERANGE, "reward_len");
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, -1), MOFB_ERANGE, "action");
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 4), MOFB_ERANGE,
               "action 4 is out of range [0, 4)");
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, INT32_MIN), MOFB_ERANGE, "action");
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, INT32_MAX), MOFB_ERANGE, "action");
  /* Rejected arguments do not advance or end the episode. */
  assert_int_equal(steps_of(env), 0);
  terminated = truncated = 7;
  expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 1));
  assert_int_equal(terminated, 1); /* (1, 0) is the first treasure */
  assert_int_equal(truncated, 0);
  expect_double_eq(reward[0], 1.0);
  expect_double_eq(reward[1], -1.0);
  expect_double_eq(obs[0], 1.0);
  expect_double_eq(obs[1], 0.0);
  assert_int_equal(steps_of(env), 1);

  /* After the end: ESTATE until the next reset, whatever the action. */
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 0), MOFB_ESTATE, "ended");
  expect_error(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 3), MOFB_ESTATE,
               "reset");
  assert_int_equal(steps_of(env), 1);
  reset2(env);
  assert_int_equal(steps_of(env), 0);
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 3));
  assert_int_equal(steps_of(env), 1);

  /* FTN has 2 actions. */
  {
    mofb_env *ftn = make_env("ftn-6");
    double r6[6];
    expect_ok(mofb_env_reset(obs, 2, ftn, 0));
    expect_error(mofb_env_step(obs, 2, r6, 6, NULL, NULL, ftn, 2), MOFB_ERANGE,
                 "out of range [0, 2)");
    expect_error(mofb_env_step(obs, 2, r6, 2, NULL, NULL, ftn, 0), MOFB_ERANGE, "reward_len");
    mofb_env_destroy(ftn);
  }
  mofb_env_destroy(env);
}

static void run_path_to_deepest(const char *id, double treasure, int start_col) {
  mofb_env *env = make_env(id);
  double obs[2], reward[2], total[2] = {0, 0};
  int row = 0, col = start_col;
  size_t k;
  expect_ok(mofb_env_reset(obs, 2, env, 42));
  expect_double_eq(obs[0], 0.0);
  expect_double_eq(obs[1], (double)start_col);
  for (k = 0; k < ARRAY_LEN(kPathTo124); ++k) {
    int32_t terminated = -1, truncated = -1;
    const int last = k + 1 == ARRAY_LEN(kPathTo124);
    expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, kPathTo124[k]));
    row += kMoveRow[kPathTo124[k]];
    col += kMoveCol[kPathTo124[k]];
    expect_double_eq(obs[0], (double)row);
    expect_double_eq(obs[1], (double)col);
    assert_int_equal(terminated, last ? 1 : 0);
    assert_int_equal(truncated, 0);
    expect_double_eq(reward[0], last ? treasure : 0.0);
    expect_double_eq(reward[1], -1.0);
    total[0] += reward[0];
    total[1] += reward[1];
    assert_int_equal(steps_of(env), k + 1);
  }
  expect_double_eq(obs[0], 10.0);
  expect_double_eq(obs[1], (double)(start_col + 9));
  expect_double_eq(total[0], treasure);
  expect_double_eq(total[1], -19.0);
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 0), MOFB_ESTATE, "ended");
  mofb_env_destroy(env);
}

static void test_dst_shortest_path_episodes(void **state) {
  (void)state;
  run_path_to_deepest("dst-concave", 124.0, 0);
  run_path_to_deepest("deep-sea-treasure-concave-v0", 124.0, 0);
  run_path_to_deepest("dst-convex", 23.7, 0);
  run_path_to_deepest("dst-mirrored", 124.0, 10);
}

static void test_dst_bumping_rocks_and_edges(void **state) {
  mofb_env *env = make_env("dst-convex");
  double obs[2], reward[2];
  int32_t terminated, truncated;
  (void)state;
  reset2(env);
  /* Left from (0, 0) leaves the agent in place at the usual -1 cost. */
  expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 2));
  expect_double_eq(obs[0], 0.0);
  expect_double_eq(obs[1], 0.0);
  expect_double_eq(reward[0], 0.0);
  expect_double_eq(reward[1], -1.0);
  assert_int_equal(terminated, 0);
  /* Right to (0, 1), down to (1, 1), left onto the 0.7 treasure at (1, 0). */
  expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 3));
  expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 1));
  expect_double_eq(obs[0], 1.0);
  expect_double_eq(obs[1], 1.0);
  assert_int_equal(terminated, 0);
  expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 2));
  assert_int_equal(terminated, 1);
  expect_double_eq(reward[0], 0.7);
  /* Right, right, down, down, down: (3, 2), the 11.5 treasure. */
  reset2(env);
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 3));
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 3));
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 1));
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 1));        /* (2, 2) */
  expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, NULL, env, 1)); /* (3, 2) */
  expect_double_eq(obs[0], 3.0);
  expect_double_eq(obs[1], 2.0);
  expect_double_eq(reward[0], 11.5);
  assert_int_equal(terminated, 1);
  /* The first 11 moves of the deep path reach (5, 6); left of it, (5, 5), is rock. */
  reset2(env);
  {
    int k;
    for (k = 0; k < 11; ++k) {
      expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, kPathTo124[k]));
    }
  }
  expect_double_eq(obs[0], 5.0);
  expect_double_eq(obs[1], 6.0);
  terminated = -1;
  expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 2));
  expect_double_eq(obs[0], 5.0);
  expect_double_eq(obs[1], 6.0);
  expect_double_eq(reward[0], 0.0);
  expect_double_eq(reward[1], -1.0);
  assert_int_equal(terminated, 0);
  assert_int_equal(truncated, 0);
  assert_int_equal(steps_of(env), 12);
  mofb_env_destroy(env);
}

static void test_dst_scaled_observations(void **state) {
  mofb_env_options opts = MOFB_ENV_OPTIONS_INIT;
  mofb_env *env;
  double obs[2], reward[2];
  (void)state;
  opts.obs_mode = MOFB_OBS_SCALED;
  env = make_env_opts("dst-mirrored", &opts);
  expect_ok(mofb_env_reset(obs, 2, env, 0));
  expect_double_eq(obs[0], 0.0);
  expect_near(obs[1], 1.0, 1e-12);
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 3));
  expect_near(obs[1], 1.1, 1e-12);
  mofb_env_destroy(env);
}

static void test_dst_truncation_at_100(void **state) {
  mofb_env *env = make_env("dst-convex");
  double obs[2], reward[2];
  int k;
  (void)state;
  reset2(env);
  for (k = 1; k <= 100; ++k) {
    int32_t terminated = -1, truncated = -1;
    expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 0));
    assert_int_equal(terminated, 0);
    assert_int_equal(truncated, k == 100 ? 1 : 0);
    expect_double_eq(obs[0], 0.0);
    expect_double_eq(obs[1], 0.0);
    expect_double_eq(reward[0], 0.0);
    expect_double_eq(reward[1], -1.0);
  }
  assert_int_equal(steps_of(env), 100);
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 0), MOFB_ESTATE, "ended");
  assert_int_equal(steps_of(env), 100);
  /* A new episode gets a new budget. */
  reset2(env);
  assert_int_equal(steps_of(env), 0);
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 0));
  mofb_env_destroy(env);
}

static void test_max_steps_option(void **state) {
  mofb_env_options opts = MOFB_ENV_OPTIONS_INIT;
  mofb_env *env;
  double obs[2], reward[6];
  int32_t terminated, truncated;
  int k;
  (void)state;

  /* DST with 5 steps. */
  opts.max_steps = 5;
  env = make_env_opts("dst-concave", &opts);
  reset2(env);
  for (k = 1; k <= 5; ++k) {
    expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 3));
    assert_int_equal(terminated, 0);
    assert_int_equal(truncated, k == 5);
  }
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 3), MOFB_ESTATE, "reset");
  mofb_env_destroy(env);

  /* A limit above the registered 100. */
  opts.max_steps = 150;
  env = make_env_opts("dst-convex", &opts);
  reset2(env);
  for (k = 1; k <= 150; ++k) {
    expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 0));
    assert_int_equal(truncated, k == 150);
  }
  mofb_env_destroy(env);

  /* The step that reaches the limit reports truncated even when it also terminates. */
  opts.max_steps = 1;
  env = make_env_opts("dst-convex", &opts);
  reset2(env);
  expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 1));
  assert_int_equal(terminated, 1);
  assert_int_equal(truncated, 1);
  expect_double_eq(reward[0], 0.7);
  mofb_env_destroy(env);

  /* Fruit tree: no registered limit; a limit of 3 truncates before the leaves. */
  opts.max_steps = 3;
  env = make_env_opts("ftn-6", &opts);
  expect_ok(mofb_env_reset(obs, 2, env, 0));
  for (k = 1; k <= 3; ++k) {
    expect_ok(mofb_env_step(obs, 2, reward, 6, &terminated, &truncated, env, 1));
    assert_int_equal(terminated, 0);
    assert_int_equal(truncated, k == 3);
  }
  mofb_env_destroy(env);
}

static void test_fruit_tree_episodes(void **state) {
  static const struct {
    const char *id;
    int depth;
  } trees[] = {{"ftn-5", 5}, {"ftn-6", 6}, {"ftn-7", 7}};
  size_t t;
  (void)state;
  for (t = 0; t < ARRAY_LEN(trees); ++t) {
    const int depth = trees[t].depth;
    const size_t leaves = (size_t)1 << depth;
    mofb_env *env = make_env(trees[t].id);
    double *front = (double *)malloc(leaves * 6 * sizeof(double));
    size_t num = 0, leaf;
    assert_non_null(front);
    expect_ok(mofb_env_reference_front(front, leaves * 6, &num, env, 1.0, NULL, 0, 0));
    assert_int_equal(num, leaves);
    for (leaf = 0; leaf < leaves; ++leaf) {
      double obs[2], reward[6];
      int k, j;
      size_t pos = 0;
      expect_ok(mofb_env_reset(obs, 2, env, leaf));
      expect_double_eq(obs[0], 0.0);
      expect_double_eq(obs[1], 0.0);
      for (k = 0; k < depth; ++k) {
        const int32_t action = (int32_t)((leaf >> (depth - 1 - k)) & 1u);
        int32_t terminated = -1, truncated = -1;
        expect_ok(mofb_env_step(obs, 2, reward, 6, &terminated, &truncated, env, action));
        pos = 2 * pos + (size_t)action;
        expect_double_eq(obs[0], (double)(k + 1));
        expect_double_eq(obs[1], (double)pos);
        assert_int_equal(terminated, k + 1 == depth);
        assert_int_equal(truncated, 0);
        for (j = 0; j < 6; ++j) {
          expect_double_eq(reward[j], k + 1 == depth ? front[leaf * 6 + j] : 0.0);
        }
      }
      assert_int_equal(pos, leaf);
      /* (Counted once below, not once per leaf.) */
      assert_int_equal(mofb_env_step(obs, 2, reward, 6, NULL, NULL, env, 0), MOFB_ESTATE);
    }
    expect_error(mofb_env_step(NULL, 0, NULL, 0, NULL, NULL, env, 0), MOFB_ERANGE, "obs_len");
    {
      double obs[2], reward[6];
      expect_error(mofb_env_step(obs, 2, reward, 6, NULL, NULL, env, 1), MOFB_ESTATE,
                   "episode has ended");
    }
    if (depth == 6) {
      int j;
      for (j = 0; j < 6; ++j) {
        expect_near(front[0 * 6 + j], kFtn6Leaf0[j], 1e-12);
        expect_near(front[5 * 6 + j], kFtn6Leaf5[j], 1e-12);
        expect_near(front[63 * 6 + j], kFtn6Leaf63[j], 1e-12);
      }
    }
    free(front);
    mofb_env_destroy(env);
  }
}

static void test_fruit_tree_leaf5_by_hand(void **state) {
  /* Leaf 5 of depth 6 is L, L, L, R, L, R (fruit_tree.json "000101"). */
  static const int32_t path[6] = {0, 0, 0, 1, 0, 1};
  mofb_env_options opts = MOFB_ENV_OPTIONS_INIT;
  mofb_env *env;
  double obs[2], reward[6];
  int32_t terminated = 0;
  int k, j;
  (void)state;
  opts.obs_mode = MOFB_OBS_SCALED;
  env = make_env_opts("fruit-tree-v0", &opts);
  expect_ok(mofb_env_reset(obs, 2, env, 0));
  for (k = 0; k < 6; ++k) {
    expect_ok(mofb_env_step(obs, 2, reward, 6, &terminated, NULL, env, path[k]));
  }
  assert_int_equal(terminated, 1);
  expect_double_eq(obs[0], 1.0);
  expect_near(obs[1], 5.0 / 63.0, 1e-15);
  for (j = 0; j < 6; ++j) expect_near(reward[j], kFtn6Leaf5[j], 1e-12);
  mofb_env_destroy(env);
}

static void test_episode_steps_errors(void **state) {
  mofb_env *env = make_env("ftn-5");
  uint64_t n = 99;
  (void)state;
  expect_error(mofb_env_episode_steps(NULL, env), MOFB_EINVAL, "out");
  expect_error(mofb_env_episode_steps(&n, NULL), MOFB_EINVAL, "env");
  expect_ok(mofb_env_episode_steps(&n, env));
  assert_int_equal(n, 0);
  mofb_env_destroy(env);
}

/* --- Clone --------------------------------------------------------------------------------- */

static void test_clone(void **state) {
  mofb_env_options opts = MOFB_ENV_OPTIONS_INIT;
  mofb_env *env, *copy = SENTINEL_ENV;
  mofb_env_spec a = MOFB_ENV_SPEC_INIT, b = MOFB_ENV_SPEC_INIT;
  double obs[2], reward[2], low[2], high[2];
  (void)state;
  opts.obs_mode = MOFB_OBS_SCALED;
  opts.max_steps = 4;
  env = make_env_opts("dst-concave", &opts);

  expect_error(mofb_env_clone(NULL, env), MOFB_EINVAL, "out");
  expect_error(mofb_env_clone(&copy, NULL), MOFB_EINVAL, "env");
  assert_null(copy);

  reset2(env);
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 3));
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 3));
  copy = SENTINEL_ENV;
  expect_ok(mofb_env_clone(&copy, env));
  assert_non_null(copy);
  assert_true(copy != env && copy != SENTINEL_ENV);

  /* Same spec, options included. */
  expect_ok(mofb_env_get_spec(&a, env));
  expect_ok(mofb_env_get_spec(&b, copy));
  assert_int_equal(b.max_steps, 4);
  assert_int_equal(a.obs_dim, b.obs_dim);
  assert_string_equal(a.name, b.name);
  expect_ok(mofb_env_obs_bounds(low, high, 2, copy));
  expect_near(high[1], 1.0, 1e-12);

  /* The copy starts in the initial state: not reset. */
  assert_int_equal(steps_of(copy), 0);
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, copy, 0), MOFB_ESTATE,
               "before the first reset");
  expect_ok(mofb_env_reset(obs, 2, copy, 0));
  expect_double_eq(obs[1], 0.0);
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, copy, 1));
  /* Scaled observation of (1, 0): the 1-treasure. */
  expect_near(obs[0], 0.1, 1e-12);
  expect_double_eq(reward[0], 1.0);

  /* The original is untouched by the copy and vice versa. */
  assert_int_equal(steps_of(env), 2);
  expect_ok(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 3));
  expect_near(obs[1], 0.3, 1e-12);
  expect_double_eq(obs[0], 0.0);
  assert_int_equal(steps_of(env), 3);
  assert_int_equal(steps_of(copy), 1);

  /* Destroying the original leaves the copy usable, names included. */
  mofb_env_destroy(env);
  {
    const char *name = NULL;
    expect_ok(mofb_env_objective_name(&name, copy, 0));
    assert_string_equal(name, "treasure");
    expect_ok(mofb_env_get_spec(&b, copy));
    assert_string_equal(b.name, "dst-concave");
  }
  reset2(copy);
  mofb_env_destroy(copy);
}

/* --- Batches ------------------------------------------------------------------------------- */

static void assert_all_steps(mofb_env *const *envs, size_t n, uint64_t expected) {
  size_t i;
  for (i = 0; i < n; ++i) assert_int_equal(steps_of(envs[i]), expected);
}

static void test_reset_batch_errors(void **state) {
  mofb_env *e[3];
  mofb_env *ftn = make_env("ftn-6");
  mofb_env *with_null[3];
  mofb_env *twice[3];
  mofb_env *mixed[2];
  double obs[8];
  double o[2], r[2];
  (void)state;
  e[0] = make_env("dst-convex");
  e[1] = make_env("dst-concave");
  e[2] = make_env("dst-convex");

  /* Give e[0] a running episode with 2 steps: a rejected batch reset must keep it. */
  reset2(e[0]);
  expect_ok(mofb_env_step(o, 2, r, 2, NULL, NULL, e[0], 3));
  expect_ok(mofb_env_step(o, 2, r, 2, NULL, NULL, e[0], 3));

  with_null[0] = e[0];
  with_null[1] = NULL;
  with_null[2] = e[2];
  twice[0] = e[0];
  twice[1] = e[1];
  twice[2] = e[0];
  mixed[0] = e[0];
  mixed[1] = ftn;

  expect_error(mofb_env_reset_batch(obs, 6, NULL, 3, 0), MOFB_EINVAL, "envs");
  expect_error(mofb_env_reset_batch(obs, 0, e, 0, 0), MOFB_ERANGE, "num_envs");
  expect_error(mofb_env_reset_batch(obs, 6, with_null, 3, 0), MOFB_EINVAL, "envs[1]");
  assert_int_equal(steps_of(e[0]), 2);
  expect_error(mofb_env_reset_batch(obs, 5, e, 3, 0), MOFB_ERANGE, "obs_len");
  expect_error(mofb_env_reset_batch(obs, 7, e, 3, 0), MOFB_ERANGE, "obs_len is 7, expected 6");
  expect_error(mofb_env_reset_batch(obs, 2, e, 3, 0), MOFB_ERANGE, "obs_len");
  expect_error(mofb_env_reset_batch(NULL, 6, e, 3, 0), MOFB_EINVAL, "obs_out");
  expect_error(mofb_env_reset_batch(obs, 4, mixed, 2, 0), MOFB_EINVAL, "different dimensions");
  expect_error(mofb_env_reset_batch(obs, 6, twice, 3, 0), MOFB_EINVAL, "repeats envs[0]");
  assert_int_equal(steps_of(e[0]), 2);
  /* e[0] is still mid-episode after all those rejections. */
  expect_ok(mofb_env_step(o, 2, r, 2, NULL, NULL, e[0], 3));
  assert_int_equal(steps_of(e[0]), 3);

  mofb_env_destroy(e[0]);
  mofb_env_destroy(e[1]);
  mofb_env_destroy(e[2]);
  mofb_env_destroy(ftn);
}

static void test_step_batch_errors(void **state) {
  mofb_env *e[3];
  mofb_env *fresh = make_env("dst-convex");
  mofb_env *ftn = make_env("ftn-6");
  mofb_env *with_null[3], *twice[3], *mixed[2], *not_reset[3];
  double obs[6], reward[6];
  int32_t actions[3] = {3, 3, 3};
  int32_t bad_low[3] = {3, 3, -1};
  int32_t bad_high[3] = {4, 0, 0};
  int32_t term[3], trunc[3];
  (void)state;
  e[0] = make_env("dst-convex");
  e[1] = make_env("dst-convex");
  e[2] = make_env("dst-mirrored");
  expect_ok(mofb_env_reset_batch(obs, 6, e, 3, 0));
  expect_ok(mofb_env_reset(obs, 2, ftn, 0));

  with_null[0] = e[0];
  with_null[1] = e[1];
  with_null[2] = NULL;
  twice[0] = e[0];
  twice[1] = e[1];
  twice[2] = e[1];
  mixed[0] = e[0];
  mixed[1] = ftn;
  not_reset[0] = e[0];
  not_reset[1] = e[1];
  not_reset[2] = fresh;

#define STEP_B(o, ol, r, rl, t, u, fl, envs, n, a, al) \
  mofb_env_step_batch((o), (ol), (r), (rl), (t), (u), (fl), (envs), (n), (a), (al))

  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, NULL, 3, actions, 3), MOFB_EINVAL, "envs");
  expect_error(STEP_B(obs, 0, reward, 0, NULL, NULL, 0, e, 0, actions, 0), MOFB_ERANGE, "num_envs");
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, with_null, 3, actions, 3), MOFB_EINVAL,
               "envs[2] is NULL");
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, twice, 3, actions, 3), MOFB_EINVAL,
               "envs[2] repeats envs[1]");
  expect_error(STEP_B(obs, 4, reward, 4, NULL, NULL, 0, mixed, 2, actions, 2), MOFB_EINVAL,
               "envs[1] has different dimensions");
  /* A num_envs beyond the caller's arrays is refused by the lengths before envs[1..] is read
   * (found by tests/c/test_resource_limits.c: it used to walk envs first). */
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, e, (size_t)1 << 40, actions, 3),
               MOFB_ERANGE, "obs_len");
  expect_error(STEP_B(obs, 5, reward, 6, term, trunc, 3, e, 3, actions, 3), MOFB_ERANGE, "obs_len");
  expect_error(STEP_B(obs, 2, reward, 6, term, trunc, 3, e, 3, actions, 3), MOFB_ERANGE,
               "obs_len is 2, expected 6");
  expect_error(STEP_B(NULL, 6, reward, 6, term, trunc, 3, e, 3, actions, 3), MOFB_EINVAL,
               "obs_out");
  expect_error(STEP_B(obs, 6, reward, 4, term, trunc, 3, e, 3, actions, 3), MOFB_ERANGE,
               "reward_len");
  expect_error(STEP_B(obs, 6, NULL, 6, term, trunc, 3, e, 3, actions, 3), MOFB_EINVAL,
               "reward_out");
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, e, 3, NULL, 3), MOFB_EINVAL, "actions");
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, e, 3, actions, 2), MOFB_ERANGE,
               "actions_len");
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, e, 3, actions, 4), MOFB_ERANGE,
               "actions_len is 4");
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 2, e, 3, actions, 3), MOFB_ERANGE,
               "flags_len");
  expect_error(STEP_B(obs, 6, reward, 6, term, NULL, 0, e, 3, actions, 3), MOFB_ERANGE,
               "flags_len is 0, expected 3");
  expect_error(STEP_B(obs, 6, reward, 6, NULL, trunc, 4, e, 3, actions, 3), MOFB_ERANGE,
               "flags_len");
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, not_reset, 3, actions, 3), MOFB_ESTATE,
               "envs[2]");
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, e, 3, bad_low, 3), MOFB_ERANGE,
               "actions[2] = -1");
  expect_error(STEP_B(obs, 6, reward, 6, term, trunc, 3, e, 3, bad_high, 3), MOFB_ERANGE,
               "actions[0] = 4");
  /* Not one environment was stepped by a rejected batch call. */
  assert_all_steps(e, 3, 0);
  assert_int_equal(steps_of(fresh), 0);
  assert_int_equal(steps_of(ftn), 0);

  /* With both flag pointers NULL, flags_len is ignored. */
  expect_ok(STEP_B(obs, 6, reward, 6, NULL, NULL, 0, e, 3, actions, 3));
  assert_all_steps(e, 3, 1);

  /* An ended environment in the batch: ESTATE, and the others are not stepped. */
  {
    double o[2], r[2];
    int32_t terminated = 0;
    mofb_env *pair[2];
    int32_t two[2] = {0, 0};
    mofb_env *done = make_env("dst-convex");
    reset2(done);
    expect_ok(mofb_env_step(o, 2, r, 2, &terminated, NULL, done, 1));
    assert_int_equal(terminated, 1);
    pair[0] = e[0];
    pair[1] = done;
    expect_error(STEP_B(obs, 4, reward, 4, term, trunc, 2, pair, 2, two, 2), MOFB_ESTATE,
                 "envs[1] has no running episode");
    assert_int_equal(steps_of(e[0]), 1);
    assert_int_equal(steps_of(done), 1);
    mofb_env_destroy(done);
  }
#undef STEP_B
  mofb_env_destroy(e[0]);
  mofb_env_destroy(e[1]);
  mofb_env_destroy(e[2]);
  mofb_env_destroy(fresh);
  mofb_env_destroy(ftn);
}

/* A batch step of 3 clones equals three single steps on 3 other clones. */
static void test_batch_equals_single_steps(void **state) {
  mofb_env *base = make_env("dst-concave");
  mofb_env *batch[3], *single[3];
  double bobs[6], breward[6], sobs[2], sreward[2];
  int32_t bterm[3], btrunc[3];
  int k;
  size_t i;
  (void)state;
  for (i = 0; i < 3; ++i) {
    expect_ok(mofb_env_clone(&batch[i], base));
    expect_ok(mofb_env_clone(&single[i], base));
  }
  expect_ok(mofb_env_reset_batch(bobs, 6, batch, 3, 1000));
  for (i = 0; i < 3; ++i) {
    expect_ok(mofb_env_reset(sobs, 2, single[i], 1000 + i));
    expect_double_eq(bobs[2 * i], sobs[0]);
    expect_double_eq(bobs[2 * i + 1], sobs[1]);
  }
  for (k = 0; k < 6; ++k) {
    /* env 0 follows the path, env 1 bumps the surface, env 2 swims right; on the last step
     * env 1 dives onto the 1-treasure. */
    int32_t actions[3];
    actions[0] = kPathTo124[k];
    actions[1] = k == 5 ? 1 : 0;
    actions[2] = 3;
    memset(bterm, 0x7f, sizeof bterm);
    memset(btrunc, 0x7f, sizeof btrunc);
    expect_ok(mofb_env_step_batch(bobs, 6, breward, 6, bterm, btrunc, 3, batch, 3, actions, 3));
    for (i = 0; i < 3; ++i) {
      int32_t sterm = -1, strunc = -1;
      expect_ok(mofb_env_step(sobs, 2, sreward, 2, &sterm, &strunc, single[i], actions[i]));
      expect_double_eq(bobs[2 * i], sobs[0]);
      expect_double_eq(bobs[2 * i + 1], sobs[1]);
      expect_double_eq(breward[2 * i], sreward[0]);
      expect_double_eq(breward[2 * i + 1], sreward[1]);
      assert_int_equal(bterm[i], sterm);
      assert_int_equal(btrunc[i], strunc);
      assert_int_equal(steps_of(batch[i]), steps_of(single[i]));
    }
  }
  assert_int_equal(bterm[1], 1);
  expect_double_eq(breward[2], 1.0);
  assert_int_equal(bterm[0], 0);
  expect_double_eq(bobs[4], 0.0);
  expect_double_eq(bobs[5], 6.0);
  /* env 1 ended: the next batch step is refused as a whole. */
  {
    int32_t actions[3] = {0, 0, 0};
    expect_error(mofb_env_step_batch(bobs, 6, breward, 6, NULL, NULL, 0, batch, 3, actions, 3),
                 MOFB_ESTATE, "envs[1]");
    assert_int_equal(steps_of(batch[0]), 6);
    assert_int_equal(steps_of(batch[2]), 6);
  }
  /* Only one flag array. */
  {
    int32_t actions[2] = {0, 0};
    mofb_env *pair[2];
    int32_t only_trunc[2] = {5, 5};
    pair[0] = batch[0];
    pair[1] = batch[2];
    expect_ok(mofb_env_step_batch(bobs, 4, breward, 4, NULL, only_trunc, 2, pair, 2, actions, 2));
    assert_int_equal(only_trunc[0], 0);
    assert_int_equal(only_trunc[1], 0);
  }
  for (i = 0; i < 3; ++i) {
    mofb_env_destroy(batch[i]);
    mofb_env_destroy(single[i]);
  }
  mofb_env_destroy(base);
}

static void test_batch_fruit_tree(void **state) {
  mofb_env *envs[2];
  double obs[4], reward[12];
  int32_t term[2], trunc[2];
  int k;
  (void)state;
  envs[0] = make_env("ftn-6");
  envs[1] = make_env("fruit-tree-v0");
  expect_ok(mofb_env_reset_batch(obs, 4, envs, 2, 0));
  for (k = 0; k < 6; ++k) {
    /* env 0 -> leaf 0, env 1 -> leaf 63 */
    int32_t actions[2] = {0, 1};
    expect_ok(mofb_env_step_batch(obs, 4, reward, 12, term, trunc, 2, envs, 2, actions, 2));
    assert_int_equal(term[0], k == 5);
    assert_int_equal(term[1], k == 5);
  }
  expect_double_eq(obs[1], 0.0);
  expect_double_eq(obs[3], 63.0);
  for (k = 0; k < 6; ++k) {
    expect_near(reward[k], kFtn6Leaf0[k], 1e-12);
    expect_near(reward[6 + k], kFtn6Leaf63[k], 1e-12);
  }
  mofb_env_destroy(envs[0]);
  mofb_env_destroy(envs[1]);
}

/* --- Reference fronts ---------------------------------------------------------------------- */

static void test_reference_front_errors(void **state) {
  mofb_env *env = make_env("dst-concave");
  double points[20];
  size_t num = 77;
  const uint32_t out_of_range[1] = {2};
  const uint32_t repeated[2] = {1, 1};
  const uint32_t huge[1] = {0xffffffffu};
  const uint32_t ok_sel[2] = {1, 0};
  (void)state;

  expect_error(mofb_env_reference_front(points, 20, NULL, env, 1.0, NULL, 0, 0), MOFB_EINVAL,
               "num_points_out");
  expect_error(mofb_env_reference_front(points, 20, &num, NULL, 1.0, NULL, 0, 0), MOFB_EINVAL,
               "env");
  assert_int_equal(num, 0);
  num = 77;
  expect_error(mofb_env_reference_front(points, 20, &num, env, 0.0, NULL, 0, 0), MOFB_EINVAL,
               "gamma");
  assert_int_equal(num, 0);
  expect_error(mofb_env_reference_front(points, 20, &num, env, -0.5, NULL, 0, 0), MOFB_EINVAL,
               "gamma");
  expect_error(mofb_env_reference_front(points, 20, &num, env, -0.0, NULL, 0, 0), MOFB_EINVAL,
               "gamma");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 1.0000001, NULL, 0, 0), MOFB_EINVAL,
               "gamma");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 2.0, NULL, 0, 0), MOFB_EINVAL,
               "gamma");
  expect_error(mofb_env_reference_front(points, 20, &num, env, NAN, NULL, 0, 0), MOFB_EINVAL,
               "gamma");
  expect_error(mofb_env_reference_front(points, 20, &num, env, INFINITY, NULL, 0, 0), MOFB_EINVAL,
               "gamma");
  expect_error(mofb_env_reference_front(points, 20, &num, env, -INFINITY, NULL, 0, 0), MOFB_EINVAL,
               "gamma");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 1.0, out_of_range, 1, 0),
               MOFB_ERANGE, "objectives");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 1.0, huge, 1, 0), MOFB_ERANGE,
               "objectives");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 1.0, repeated, 2, 0), MOFB_EINVAL,
               "repeated");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 1.0, NULL, 1, 0), MOFB_EINVAL,
               "objectives");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 1.0, NULL, 2, 0), MOFB_EINVAL,
               "objectives is NULL");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 1.0, NULL, 0, 0x2u), MOFB_EINVAL,
               "flags");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 1.0, NULL, 0, 0x80000001u),
               MOFB_EINVAL, "flags");
  expect_error(mofb_env_reference_front(points, 20, &num, env, 1.0, NULL, 0, 0xffffffffu),
               MOFB_EINVAL, "unknown bits");
  assert_int_equal(num, 0);

  /* Output buffer problems: the count is still reported. */
  num = 0;
  expect_error(mofb_env_reference_front(points, 19, &num, env, 1.0, NULL, 0, 0), MOFB_ERANGE,
               "points_len");
  assert_int_equal(num, 10);
  num = 0;
  expect_error(mofb_env_reference_front(points, 1, &num, env, 1.0, NULL, 0, 0), MOFB_ERANGE,
               "need 20");
  assert_int_equal(num, 10);
  num = 0;
  expect_error(mofb_env_reference_front(points, 9, &num, env, 1.0, ok_sel, 1, 0), MOFB_ERANGE,
               "points_len");
  assert_int_equal(num, 10);
  num = 0;
  expect_error(mofb_env_reference_front(NULL, 20, &num, env, 1.0, NULL, 0, 0), MOFB_EINVAL,
               "points_out");
  assert_int_equal(num, 10);
  num = 0;
  expect_error(mofb_env_reference_front(points, 0, &num, env, 1.0, NULL, 0, 0), MOFB_ERANGE,
               "points_len");
  assert_int_equal(num, 10);
  mofb_env_destroy(env);
}

static void test_reference_front_counts(void **state) {
  static const struct {
    const char *id;
    size_t count;
    size_t nondominated_at_09; /* discounting makes some DST points dominated */
  } cases[] = {{"dst-convex", 10, 3}, {"dst-concave", 10, 9}, {"dst-mirrored", 10, 9},
               {"ftn-5", 32, 32},     {"ftn-6", 64, 64},      {"ftn-7", 128, 128}};
  size_t i;
  (void)state;
  for (i = 0; i < ARRAY_LEN(cases); ++i) {
    mofb_env *env = make_env(cases[i].id);
    size_t num = 0;
    expect_ok(mofb_env_reference_front(NULL, 0, &num, env, 1.0, NULL, 0, 0));
    assert_int_equal(num, cases[i].count);
    num = 0;
    expect_ok(mofb_env_reference_front(NULL, 0, &num, env, 1.0, NULL, 0, MOFB_FRONT_NONDOMINATED));
    assert_int_equal(num, cases[i].count); /* every stored point is non-dominated */
    num = 0;
    expect_ok(mofb_env_reference_front(NULL, 0, &num, env, 0.9, NULL, 0, 0));
    assert_int_equal(num, cases[i].count);
    num = 0;
    expect_ok(mofb_env_reference_front(NULL, 0, &num, env, 0.9, NULL, 0, MOFB_FRONT_NONDOMINATED));
    assert_int_equal(num, cases[i].nondominated_at_09);
    mofb_env_destroy(env);
  }
}

static void test_reference_front_values(void **state) {
  mofb_env *concave = make_env("dst-concave");
  mofb_env *convex = make_env("deep-sea-treasure-v0");
  mofb_env *mirrored = make_env("dst-mirrored");
  double points[24];
  size_t num = 0, i;
  const uint32_t swap[2] = {1, 0};
  const uint32_t treasure_only[1] = {0};
  const uint32_t time_only[1] = {1};
  double hv = 0.0;
  const double ref[2] = {0.0, -25.0};
  (void)state;

  for (i = 0; i < 24; ++i) points[i] = -12345.0;
  expect_ok(mofb_env_reference_front(points, 24, &num, concave, 1.0, NULL, 0, 0));
  assert_int_equal(num, 10);
  for (i = 0; i < 10; ++i) {
    expect_double_eq(points[2 * i], kConcaveFront[i][0]);
    expect_double_eq(points[2 * i + 1], kConcaveFront[i][1]);
  }
  /* A bigger buffer: the tail is untouched. */
  expect_double_eq(points[20], -12345.0);
  expect_double_eq(points[23], -12345.0);
  expect_ok(mofb_pareto_hypervolume(&hv, points, num, 2, ref, 2));
  expect_double_eq(hv, 1155.0);

  expect_ok(mofb_env_reference_front(points, 20, &num, mirrored, 1.0, NULL, 0, 0));
  for (i = 0; i < 10; ++i) {
    expect_double_eq(points[2 * i], kConcaveFront[i][0]);
    expect_double_eq(points[2 * i + 1], kConcaveFront[i][1]);
  }

  expect_ok(mofb_env_reference_front(points, 20, &num, convex, 1.0, NULL, 0, 0));
  for (i = 0; i < 10; ++i) {
    expect_double_eq(points[2 * i], kConvexFront[i][0]);
    expect_double_eq(points[2 * i + 1], kConvexFront[i][1]);
  }
  expect_ok(mofb_pareto_hypervolume(&hv, points, num, 2, ref, 2));
  expect_near(hv, 401.8, 1e-9);

  expect_ok(mofb_env_reference_front(points, 20, &num, concave, 0.99, NULL, 0, 0));
  assert_int_equal(num, 10);
  for (i = 0; i < 10; ++i) {
    expect_near(points[2 * i], kConcaveFront099[i][0], 1e-9);
    expect_near(points[2 * i + 1], kConcaveFront099[i][1], 1e-9);
  }

  /* Projection and reordering. */
  expect_ok(mofb_env_reference_front(points, 20, &num, concave, 1.0, swap, 2, 0));
  assert_int_equal(num, 10);
  for (i = 0; i < 10; ++i) {
    expect_double_eq(points[2 * i], kConcaveFront[i][1]);
    expect_double_eq(points[2 * i + 1], kConcaveFront[i][0]);
  }
  expect_ok(mofb_env_reference_front(points, 10, &num, concave, 1.0, treasure_only, 1, 0));
  assert_int_equal(num, 10);
  expect_double_eq(points[9], 124.0);
  expect_ok(mofb_env_reference_front(points, 10, &num, concave, 1.0, treasure_only, 1,
                                     MOFB_FRONT_NONDOMINATED));
  assert_int_equal(num, 1);
  expect_double_eq(points[0], 124.0);
  expect_ok(mofb_env_reference_front(points, 10, &num, concave, 1.0, time_only, 1,
                                     MOFB_FRONT_NONDOMINATED));
  assert_int_equal(num, 1);
  expect_double_eq(points[0], -1.0);

  /* The smallest positive gamma is accepted. */
  expect_ok(mofb_env_reference_front(points, 20, &num, concave, 1e-300, NULL, 0, 0));
  assert_int_equal(num, 10);
  expect_double_eq(points[0], 1.0);
  expect_double_eq(points[1], -1.0);

  mofb_env_destroy(concave);
  mofb_env_destroy(convex);
  mofb_env_destroy(mirrored);
}

static void test_ftn_front_projection(void **state) {
  mofb_env *env = make_env("ftn-6");
  const uint32_t fats_vitamins[2] = {2, 3};
  double points[128];
  size_t num = 0, i;
  (void)state;
  expect_ok(
      mofb_env_reference_front(NULL, 0, &num, env, 1.0, fats_vitamins, 2, MOFB_FRONT_NONDOMINATED));
  assert_int_equal(num, 10);
  num = 0;
  expect_error(mofb_env_reference_front(points, 19, &num, env, 1.0, fats_vitamins, 2,
                                        MOFB_FRONT_NONDOMINATED),
               MOFB_ERANGE, "points_len");
  assert_int_equal(num, 10);
  expect_ok(mofb_env_reference_front(points, 20, &num, env, 1.0, fats_vitamins, 2,
                                     MOFB_FRONT_NONDOMINATED));
  assert_int_equal(num, 10);
  for (i = 0; i < 10; ++i) {
    expect_near(points[2 * i], kFtn6FatsVitamins[i][0], 1e-12);
    expect_near(points[2 * i + 1], kFtn6FatsVitamins[i][1], 1e-12);
  }
  /* Without the flag: all 64 projected leaves. */
  expect_ok(mofb_env_reference_front(points, 128, &num, env, 1.0, fats_vitamins, 2, 0));
  assert_int_equal(num, 64);
  expect_near(points[0], kFtn6Leaf0[2], 1e-12);
  expect_near(points[1], kFtn6Leaf0[3], 1e-12);
  expect_near(points[10], kFtn6Leaf5[2], 1e-12);
  expect_near(points[11], kFtn6Leaf5[3], 1e-12);
  /* gamma discounts each leaf by gamma^(depth - 1). */
  expect_ok(mofb_env_reference_front(points, 128, &num, env, 0.5, fats_vitamins, 2, 0));
  expect_near(points[10], kFtn6Leaf5[2] / 32.0, 1e-12);
  mofb_env_destroy(env);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_options_init),
      cmocka_unit_test(test_spec_init),
      cmocka_unit_test(test_callbacks_init),
      cmocka_unit_test(test_init_padding_bytes),
      cmocka_unit_test(test_builtin_ids),
      cmocka_unit_test(test_create_bad_arguments),
      cmocka_unit_test(test_create_options_struct_size),
      cmocka_unit_test(test_create_aliases),
      cmocka_unit_test(test_maze_ids),
      cmocka_unit_test(test_destroy_null),
      cmocka_unit_test(test_get_spec_values),
      cmocka_unit_test(test_get_spec_struct_size),
      cmocka_unit_test(test_objective_name_errors),
      cmocka_unit_test(test_bounds),
      cmocka_unit_test(test_reset_errors),
      cmocka_unit_test(test_step_errors),
      cmocka_unit_test(test_dst_shortest_path_episodes),
      cmocka_unit_test(test_dst_bumping_rocks_and_edges),
      cmocka_unit_test(test_dst_scaled_observations),
      cmocka_unit_test(test_dst_truncation_at_100),
      cmocka_unit_test(test_max_steps_option),
      cmocka_unit_test(test_fruit_tree_episodes),
      cmocka_unit_test(test_fruit_tree_leaf5_by_hand),
      cmocka_unit_test(test_episode_steps_errors),
      cmocka_unit_test(test_clone),
      cmocka_unit_test(test_reset_batch_errors),
      cmocka_unit_test(test_step_batch_errors),
      cmocka_unit_test(test_batch_equals_single_steps),
      cmocka_unit_test(test_batch_fruit_tree),
      cmocka_unit_test(test_reference_front_errors),
      cmocka_unit_test(test_reference_front_counts),
      cmocka_unit_test(test_reference_front_values),
      cmocka_unit_test(test_ftn_front_projection),
  };
  return cmocka_run_group_tests(tests, NULL, expect_report_teardown);
}
