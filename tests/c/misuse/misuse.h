/*
 * The misuse battery: every public function of the C ABI called the ways a careless or hostile
 * caller would call it (NULL handles, outputs and arrays; zero, huge and mismatched lengths;
 * NaN and infinite numbers; unknown enum values and struct sizes; the wrong call order; failing
 * callbacks; unwritable paths). Each case asserts the status, that mofb_last_status() agrees,
 * and that mofb_last_error() names the problem (expect.h).
 *
 * The battery is one executable of several files, one per header; misuse_main.c tallies the
 * cases per function and kind, prints the table, and fails if a function listed in the linker
 * version script (the exported ABI) has no case: a new function cannot ship untested for
 * misuse.
 *
 * Include after <stdarg.h>, <stddef.h>, <setjmp.h>, <stdint.h> and <cmocka.h>.
 */
#ifndef MOFB_TESTS_MISUSE_H
#define MOFB_TESTS_MISUSE_H

#include <stdint.h>

#include "expect.h" /* tests/c */

/* What a case gets wrong. */
typedef enum misuse_kind {
  MISUSE_NULL = 0, /* a NULL handle, output, input array or string                      */
  MISUSE_LENGTH,   /* a zero, huge or mismatched length or count                          */
  MISUSE_NUMBER,   /* NaN, infinity, or a number outside its documented range             */
  MISUSE_VALUE,    /* an unknown id, name, enum value, flag or index                      */
  MISUSE_VERSION,  /* an unsupported struct_size                                          */
  MISUSE_ORDER,    /* the wrong call order or object state                                */
  MISUSE_CALLBACK, /* a user callback that fails or returns invalid data                  */
  MISUSE_IO,       /* a path that cannot be read or written                               */
  MISUSE_KIND_COUNT
} misuse_kind;

/* Records one case of `kind` against the function whose call text is `call` ("mofb_x(...)"). */
void misuse_tally(misuse_kind kind, const char *call);

/* A case expected to fail with `status` and a message containing `needle`. */
#define MISUSE(kind, call, status, needle)    \
  do {                                        \
    misuse_tally((kind), #call);              \
    expect_error((call), (status), (needle)); \
  } while (0)

/* A case for a function that returns no status (destroy, counts, strings): `check` is an
 * expression that evaluates `call` and is true when the function behaved as documented. */
#define MISUSE_SAFE(kind, call, check) \
  do {                                 \
    misuse_tally((kind), #call);       \
    assert_true(check);                \
  } while (0)

/* Each file of the battery provides its tests through one of these. */
struct misuse_group {
  const char *name;
  const struct CMUnitTest *tests;
  size_t count;
  int (*setup)(void **state);
  int (*teardown)(void **state);
};

extern const struct misuse_group misuse_errors_group;
extern const struct misuse_group misuse_env_group;
extern const struct misuse_group misuse_pareto_group;
extern const struct misuse_group misuse_agent_group;
extern const struct misuse_group misuse_job_group;

/* Shared fixtures (misuse_fixtures.c). */
mofb_env *misuse_env(const char *id);   /* a built-in environment; fails the test if it cannot */
mofb_agent *misuse_trained_agent(void); /* a small one-hot agent briefly trained on dst-convex */
/* A user-defined environment (obs_dim 2, 3 actions, 2 objectives, no clone callback) whose
 * episode terminates after `length` steps. */
mofb_env *misuse_custom_env(uint32_t length);
/* The same, counting its destroy callback's calls in *destroyed. */
mofb_env *misuse_custom_env_counted(uint32_t length, int *destroyed);
/* A directory that does not exist, and a file path inside it. */
#define MISUSE_MISSING_DIR "/nonexistent-mofb-misuse-dir"
#define MISUSE_MISSING_PATH MISUSE_MISSING_DIR "/file"

#define MISUSE_ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

#endif /* MOFB_TESTS_MISUSE_H */
