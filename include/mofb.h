/*
 * libmofb — zero-shot multi-objective reinforcement learning with Forward-Backward agents.
 *
 * This umbrella header declares the whole public C API. It is plain C99 (and valid C++), has
 * no dependency beyond the C standard library, and is stable within a SOVERSION
 * (docs/api-stability.md). The systems API for user-defined environments,
 * <mofb/sys/env_impl.h>, is included too.
 *
 * General rules (docs/conventions.md):
 *  - Handles are opaque, created with mofb_<object>_create(&out, ...) and released with
 *    mofb_<object>_destroy(); destroying NULL is a no-op. Handles are not internally
 *    synchronised: use each from one thread at a time.
 *  - Fallible functions return mofb_status; on failure mofb_last_error() describes the problem
 *    on the calling thread, naming the offending argument.
 *  - Options structs start with struct_size and are initialised with their _INIT macro or
 *    _init() function; a NULL options pointer means the defaults.
 */
#ifndef MOFB_H
#define MOFB_H

#include "mofb/agent.h"
#include "mofb/common.h"
#include "mofb/env.h"
#include "mofb/errors.h"
#include "mofb/extract.h"
#include "mofb/names.h"
#include "mofb/pareto.h"
#include "mofb/sys/env_impl.h"
#include "mofb/sys/plugin.h"
#include "mofb/version.h"

#endif /* MOFB_H */
