// Registered environments (mofb_env_register) and the plugins that register them
// (mofb/sys/plugin.h). Lives in the C shims: a registration is a C factory.
#pragma once

#include <string>

#include "mofb.h"

namespace mofb::capi {

// Creates the environment registered as `id` into *out, loading the plugins first if no such
// id is registered yet; false if there is none even then. A failing factory fails the call
// with its own status and message.
bool create_registered(mofb_env** out, const std::string& id, const mofb_env_options* opts);

// "; plugin <path> could not be loaded: <reason>" for every plugin that failed to load or to
// register, or "" (after loading them if they were not yet).
std::string plugin_failures();

}  // namespace mofb::capi
