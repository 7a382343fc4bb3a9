/*
 * Shared helpers of the cmocka C-ABI tests.
 *
 * expect_error(call, expected_status, "substring") clears this thread's last error, evaluates
 * `call` (a libmofb call returning mofb_status) and asserts that
 *   - it returned expected_status,
 *   - mofb_last_status() is expected_status,
 *   - mofb_last_error() is not NULL and contains the substring (usually the argument's name).
 * Every use counts one bad-input case; expect_report_teardown() (a cmocka group teardown)
 * prints the total as "bad-input cases: N".
 *
 * expect_ok(call) asserts MOFB_OK and prints mofb_last_error() when it is not.
 *
 * Include after <stdarg.h>, <stddef.h>, <setjmp.h>, <stdint.h> and <cmocka.h>.
 */
#ifndef MOFB_TESTS_C_EXPECT_H
#define MOFB_TESTS_C_EXPECT_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mofb.h>

static unsigned long expect_bad_input_cases = 0;

static inline void expect_error_at(mofb_status got, mofb_status want, const char *needle,
                                   const char *call, const char *file, int line) {
  const char *message = mofb_last_error();
  const mofb_status last = mofb_last_status();
  ++expect_bad_input_cases;
  if (got != want) {
    print_error("%s:%d: %s\n  returned %d (%s), expected %d (%s); last error: \"%s\"\n", file, line,
                call, (int)got, mofb_status_str(got), (int)want, mofb_status_str(want),
                message != NULL ? message : "(NULL)");
    _fail(file, line);
  }
  if (message == NULL) {
    print_error("%s:%d: %s\n  mofb_last_error() returned NULL\n", file, line, call);
    _fail(file, line);
  }
  if (last != want) {
    print_error("%s:%d: %s\n  mofb_last_status() is %d (%s), expected %d (%s)\n", file, line, call,
                (int)last, mofb_status_str(last), (int)want, mofb_status_str(want));
    _fail(file, line);
  }
  if (strstr(message, needle) == NULL) {
    print_error("%s:%d: %s\n  last error \"%s\" does not contain \"%s\"\n", file, line, call,
                message, needle);
    _fail(file, line);
  }
}

#define expect_error(call, expected_status, substring)                                          \
  do {                                                                                          \
    mofb_status expect_status_;                                                                 \
    mofb_clear_error();                                                                         \
    expect_status_ = (call);                                                                    \
    expect_error_at(expect_status_, (expected_status), (substring), #call, __FILE__, __LINE__); \
  } while (0)

static inline void expect_ok_at(mofb_status got, const char *call, const char *file, int line) {
  if (got != MOFB_OK) {
    print_error("%s:%d: %s\n  returned %d (%s); last error: \"%s\"\n", file, line, call, (int)got,
                mofb_status_str(got), mofb_last_error());
    _fail(file, line);
  }
}

#define expect_ok(call) expect_ok_at((call), #call, __FILE__, __LINE__)

/* |a - b| <= tol, with a readable message. NaN never passes. */
static inline void expect_near_at(double a, double b, double tol, const char *what,
                                  const char *file, int line) {
  if (!(fabs(a - b) <= tol)) {
    print_error("%s:%d: %s: %.17g != %.17g (tolerance %g)\n", file, line, what, a, b, tol);
    _fail(file, line);
  }
}

#define expect_near(a, b, tol) expect_near_at((a), (b), (tol), #a " ~ " #b, __FILE__, __LINE__)

/* Exact equality of doubles (bitwise values compare, -0.0 == 0.0). */
#define expect_double_eq(a, b) expect_near_at((a), (b), 0.0, #a " == " #b, __FILE__, __LINE__)

static inline int expect_report_teardown(void **state) {
  (void)state;
  printf("bad-input cases: %lu\n", expect_bad_input_cases);
  fflush(stdout);
  return 0;
}

/* Fills a stretch of the stack with 0xA5 through a call the compiler cannot inline, so that a
 * library function that copies uninitialised bytes (e.g. struct padding) into a caller's
 * struct shows up as 0xA5 bytes instead of lucky zeros. */
static inline void dirty_stack_impl(void) {
  volatile unsigned char buffer[8192];
  size_t i;
  for (i = 0; i < sizeof buffer; ++i) buffer[i] = 0xA5;
}
static inline void dirty_stack(void) {
  void (*volatile impl)(void) = dirty_stack_impl;
  impl();
}

#endif /* MOFB_TESTS_C_EXPECT_H */
