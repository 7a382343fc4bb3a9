/* Misuse of errors.h and version.h: functions without a status, so each case checks the
 * documented safe result. */
#include <limits.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include <mofb.h>

#include "misuse/misuse.h"

static int is_unknown(const char *text) {
  return text != NULL && strcmp(text, "unknown status") == 0;
}

static void status_str_of_any_int(void **state) {
  /* C enums are ints: a caller may pass any value, including ones no status has. */
  const int values[] = {1, 2, -12, -99, -100, 12345, INT_MIN, INT_MAX};
  size_t i;
  (void)state;
  for (i = 0; i < MISUSE_ARRAY_LEN(values); ++i)
    MISUSE_SAFE(MISUSE_VALUE, mofb_status_str((mofb_status)values[i]),
                is_unknown(mofb_status_str((mofb_status)values[i])));
}

static void last_error_in_every_state(void **state) {
  mofb_env *env = NULL;
  (void)state;
  mofb_clear_error();
  /* Nothing recorded yet on this thread: "" and MOFB_OK, never NULL. */
  MISUSE_SAFE(MISUSE_ORDER, mofb_last_error(), strcmp(mofb_last_error(), "") == 0);
  MISUSE_SAFE(MISUSE_ORDER, mofb_last_status(), mofb_last_status() == MOFB_OK);
  /* Clearing twice is harmless. */
  MISUSE_SAFE(MISUSE_ORDER, mofb_clear_error(),
              (mofb_clear_error(), mofb_clear_error(), mofb_last_status() == MOFB_OK));
  /* After a failure, both describe it... */
  assert_int_equal(mofb_env_create(&env, NULL, NULL), MOFB_EINVAL);
  MISUSE_SAFE(MISUSE_ORDER, mofb_last_error(), strstr(mofb_last_error(), "id") != NULL);
  MISUSE_SAFE(MISUSE_ORDER, mofb_last_status(), mofb_last_status() == MOFB_EINVAL);
  /* ... until cleared. */
  MISUSE_SAFE(
      MISUSE_ORDER, mofb_clear_error(),
      (mofb_clear_error(), strcmp(mofb_last_error(), "") == 0 && mofb_last_status() == MOFB_OK));
}

/* mofb_error_set (for callbacks and bindings) with a status that is not an error, one outside
 * mofb_status, and a NULL message: recorded as MOFB_EINVAL, and with the status's name. */
static void error_set_with_bad_arguments(void **state) {
  (void)state;
  MISUSE_SAFE(MISUSE_VALUE, mofb_error_set(MOFB_OK, "x"),
              mofb_error_set(MOFB_OK, "x") == MOFB_EINVAL && mofb_last_status() == MOFB_EINVAL);
  MISUSE_SAFE(MISUSE_VALUE, mofb_error_set((mofb_status)INT_MIN, "x"),
              mofb_error_set((mofb_status)INT_MIN, "x") == MOFB_EINVAL);
  MISUSE_SAFE(MISUSE_NULL, mofb_error_set(MOFB_EIO, NULL),
              mofb_error_set(MOFB_EIO, NULL) == MOFB_EIO &&
                  strcmp(mofb_last_error(), mofb_status_str(MOFB_EIO)) == 0);
  mofb_clear_error();
}

static void version_matches_the_headers(void **state) {
  (void)state;
  /* A client compiled against other headers detects the mismatch with these. */
  MISUSE_SAFE(MISUSE_VERSION, mofb_version(), mofb_version() / 10000 == MOFB_VERSION_MAJOR);
  MISUSE_SAFE(MISUSE_VERSION, mofb_version(), mofb_version() == MOFB_VERSION_NUMBER);
  MISUSE_SAFE(
      MISUSE_VERSION, mofb_version_string(),
      mofb_version_string() != NULL && strcmp(mofb_version_string(), MOFB_VERSION_STRING) == 0);
}

/* The names of enum values: NULL outputs, unknown kinds, values, indices and names. */
static void enum_names_with_bad_arguments(void **state) {
  const char *name = NULL;
  int32_t value = 0;
  (void)state;
  MISUSE_SAFE(MISUSE_VALUE, mofb_enum_count(-1), mofb_enum_count(-1) == 0);
  MISUSE_SAFE(MISUSE_VALUE, mofb_enum_count(999), mofb_enum_count(999) == 0);
  MISUSE(MISUSE_NULL, mofb_enum_entry(NULL, &name, MOFB_ENUM_JOB_STATE, 0), MOFB_EINVAL,
         "value_out is NULL");
  MISUSE(MISUSE_NULL, mofb_enum_entry(&value, NULL, MOFB_ENUM_JOB_STATE, 0), MOFB_EINVAL,
         "name_out is NULL");
  MISUSE(MISUSE_VALUE, mofb_enum_entry(&value, &name, 999, 0), MOFB_EINVAL, "mofb_enum_kind");
  MISUSE(MISUSE_LENGTH, mofb_enum_entry(&value, &name, MOFB_ENUM_JOB_STATE, 5), MOFB_ERANGE,
         "index 5");
  MISUSE(MISUSE_NULL, mofb_enum_name(NULL, MOFB_ENUM_JOB_STATE, 0), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_VALUE, mofb_enum_name(&name, -1, 0), MOFB_EINVAL, "mofb_enum_kind");
  MISUSE(MISUSE_VALUE, mofb_enum_name(&name, MOFB_ENUM_JOB_STATE, 77), MOFB_EINVAL, "value 77");
  MISUSE(MISUSE_NULL, mofb_enum_value(NULL, MOFB_ENUM_UTILITY_KIND, "linear"), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_NULL, mofb_enum_value(&value, MOFB_ENUM_UTILITY_KIND, NULL), MOFB_EINVAL,
         "name is NULL");
  MISUSE(MISUSE_VALUE, mofb_enum_value(&value, 999, "linear"), MOFB_EINVAL, "mofb_enum_kind");
  MISUSE(MISUSE_VALUE, mofb_enum_value(&value, MOFB_ENUM_UTILITY_KIND, "Linear"), MOFB_ENOTFOUND,
         "not one of linear, chebyshev");
}

/* The protocol presets and the metrics' serialisation: NULL pointers, unknown protocols, short
 * buffers, and a struct_size no library knows. */
static void presets_and_metrics_json_with_bad_arguments(void **state) {
  mofb_job_options opts = MOFB_JOB_OPTIONS_INIT;
  mofb_front_metrics metrics = MOFB_FRONT_METRICS_INIT;
  char text[8];
  size_t length = 0;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_job_options_apply_protocol(NULL, MOFB_PROTOCOL_PAPER), MOFB_EINVAL,
         "opts is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_options_apply_protocol(&opts, 7), MOFB_EINVAL,
         "not a mofb_job_protocol");
  assert_int_equal(opts.subset_size, 0); /* a refused call changes nothing */
  opts.struct_size = 3;
  MISUSE(MISUSE_VERSION, mofb_job_options_apply_protocol(&opts, MOFB_PROTOCOL_PAPER), MOFB_EVERSION,
         "struct_size");
  MISUSE(MISUSE_NULL, mofb_front_metrics_json(text, sizeof text, NULL, &metrics), MOFB_EINVAL,
         "length_out is NULL");
  MISUSE(MISUSE_NULL, mofb_front_metrics_json(text, sizeof text, &length, NULL), MOFB_EINVAL,
         "metrics is NULL");
  MISUSE(MISUSE_NULL, mofb_front_metrics_json(NULL, 4, &length, &metrics), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_LENGTH, mofb_front_metrics_json(text, sizeof text, &length, &metrics), MOFB_ERANGE,
         "out_len is 8");
  assert_true(length > sizeof text); /* the length it needs, for a second call */
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(presets_and_metrics_json_with_bad_arguments),
    cmocka_unit_test(enum_names_with_bad_arguments),
    cmocka_unit_test(status_str_of_any_int),
    cmocka_unit_test(last_error_in_every_state),
    cmocka_unit_test(error_set_with_bad_arguments),
    cmocka_unit_test(version_matches_the_headers),
};

const struct misuse_group misuse_errors_group = {"misuse: errors and version", tests,
                                                 MISUSE_ARRAY_LEN(tests), NULL, NULL};
