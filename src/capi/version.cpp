#include "mofb.h"

extern "C" {

unsigned mofb_version(void) { return MOFB_VERSION_NUMBER; }

const char* mofb_version_string(void) { return MOFB_VERSION_STRING; }

}  // extern "C"
