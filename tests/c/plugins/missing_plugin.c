/* A test plugin that needs a library the loader cannot find (as the MuJoCo plugin without
 * libmujoco): dlopen fails, and libmofb reports why. */
#include <mofb.h>

int mofb_test_missing_dependency(void);

__attribute__((visibility("default"))) mofb_status mofb_plugin_register(uint32_t abi_minor) {
  (void)abi_minor;
  return mofb_test_missing_dependency() == 42 ? MOFB_OK : MOFB_EINTERNAL;
}
