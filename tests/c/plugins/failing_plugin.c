/* A test plugin whose entry point fails: libmofb skips it and names it for unknown ids. */
#include <mofb.h>

__attribute__((visibility("default"))) mofb_status mofb_plugin_register(uint32_t abi_minor) {
  (void)abi_minor;
  return mofb_error_set(MOFB_EVERSION, "needs a library from the future");
}
