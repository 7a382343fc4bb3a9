/* Compiles the public header on its own with strict C and C++ flags (see CMakeLists.txt), and uses
 * a few of its declarations so that the initialiser macros are exercised too. */
#include <mofb.h>

int main(void) {
  mofb_env_options options = MOFB_ENV_OPTIONS_INIT;
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  (void)options;
  (void)spec;
  (void)callbacks;
  return MOFB_VERSION_CHECK(1, 0, 0) ? 0 : 1;
}
