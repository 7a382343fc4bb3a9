/*
 * libmofb — plugins: shared libraries that provide environments by id.
 *
 * A plugin is a shared library, named libmofb-<name>.so, in one of the plugin directories:
 * those listed in the environment variable MOFB_PLUGIN_PATH (separated by ':'), or, when it is
 * unset, the installation's (<libdir>/mofb/plugins, e.g. /usr/lib/x86_64-linux-gnu/mofb/plugins).
 * libmofb loads every plugin there once, the first time an id is asked for that is neither
 * built in nor registered (or when the registered ids are listed), and calls the plugin's
 * entry point, which registers its ids with mofb_env_register() (env.h). Plugins are never
 * unloaded.
 *
 * A plugin links libmofb.so.1 and uses only the public API: its environments are user-defined
 * ones (mofb/sys/env_impl.h) made by the factories it registers. One that cannot be loaded (a
 * library it needs is missing) or whose entry point fails is skipped, and mofb_env_create()'s
 * MOFB_ENOTFOUND message for an unknown id names it with the loader's reason. So the MuJoCo
 * environments (package mofb-plugin-mujoco) need nothing of a user who does not install them.
 */
#ifndef MOFB_SYS_PLUGIN_H
#define MOFB_SYS_PLUGIN_H

#include "../common.h"
#include "../env.h"
#include "../errors.h"

MOFB_BEGIN_DECL

/* The entry point every plugin exports, by this name. `abi_minor` is the ABI 1.x minor
 * version of the loading library (MOFB_VERSION_MINOR of its build): a plugin that needs a later
 * one returns MOFB_EVERSION. Returns MOFB_OK once its ids are registered. */
typedef mofb_status MOFB_CALLBACK(mofb_plugin_register_fn)(uint32_t abi_minor);
#define MOFB_PLUGIN_ENTRY_NAME "mofb_plugin_register"

MOFB_END_DECL

#endif /* MOFB_SYS_PLUGIN_H */
