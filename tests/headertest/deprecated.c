/* MOFB_DEPRECATED must make a call to the function it marks warn with its message: the test
 * compiles this file and expects the warning, naming the replacement. */
#include <mofb.h>

MOFB_DEPRECATED("use mofb_replacement_for_this_test")
MOFB_API int mofb_deprecated_for_this_test(void);

int caller(void);
int caller(void) { return mofb_deprecated_for_this_test(); }
