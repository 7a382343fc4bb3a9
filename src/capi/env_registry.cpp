// The registry of environment factories, and the plugin loader that fills it.
//
// Written by hand: a registry is a map under a mutex, and the loader a scan of directories
// with dlopen, which no Debian-packaged library does for a C ABI of our own.
#include "capi/env_registry.h"

#include <dirent.h>
#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <sstream>
#include <vector>

#include "capi/env_handle.h"
#include "capi/marshal.h"
#include "core/env/maze.h"
#include "core/env/registry.h"

#ifndef MOFB_PLUGIN_DIR
#define MOFB_PLUGIN_DIR "/usr/lib/mofb/plugins"
#endif

namespace mofb::capi {
namespace {

struct Registration {
  std::string id;
  mofb_env_factory_fn factory;
  void* data;
};

struct Registry {
  std::mutex mutex;
  // A deque: ids handed out by mofb_env_registered_id stay where they are as others arrive.
  std::deque<Registration> entries;

  const Registration* find(const std::string& id) {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const Registration& r : entries) {
      if (r.id == id) return &r;
    }
    return nullptr;
  }
};

Registry& registry() {
  static Registry instance;
  return instance;
}

struct Plugins {
  std::mutex mutex;
  bool loaded = false;
  std::string failures;
};

Plugins& plugins() {
  static Plugins instance;
  return instance;
}

// The plugin directories: MOFB_PLUGIN_PATH's entries, or the installation's.
std::vector<std::string> plugin_directories() {
  const char* path = std::getenv("MOFB_PLUGIN_PATH");
  std::vector<std::string> out;
  if (path == nullptr) {
    out.emplace_back(MOFB_PLUGIN_DIR);
    return out;
  }
  std::stringstream in(path);
  std::string dir;
  while (std::getline(in, dir, ':')) {
    if (!dir.empty()) out.push_back(dir);
  }
  return out;
}

// The libmofb-*.so files of `dir`, sorted (the order of registration is then the same on
// every machine).
std::vector<std::string> plugin_files(const std::string& dir) {
  std::vector<std::string> out;
  DIR* handle = opendir(dir.c_str());
  if (handle == nullptr) return out;
  while (const dirent* entry = readdir(handle)) {
    const std::string name = entry->d_name;
    const bool prefix = name.rfind("libmofb-", 0) == 0;
    const bool suffix = name.size() > 3 && name.compare(name.size() - 3, 3, ".so") == 0;
    if (prefix && suffix) out.push_back(dir + "/" + name);
  }
  closedir(handle);
  std::sort(out.begin(), out.end());
  return out;
}

// Loads one plugin and calls its entry point; the reason it failed, or "".
std::string load_plugin(const std::string& file) {
  void* library = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* reason = dlerror();
    return reason != nullptr ? reason : "dlopen failed";
  }
  auto entry = reinterpret_cast<mofb_plugin_register_fn>(dlsym(library, MOFB_PLUGIN_ENTRY_NAME));
  if (entry == nullptr) {
    dlclose(library);
    return "it exports no " MOFB_PLUGIN_ENTRY_NAME;
  }
  const std::uint64_t errors_before = error_count();
  const mofb_status status = entry(MOFB_VERSION_MINOR);
  if (status != MOFB_OK) {
    // Its registrations (if any) stay: the library is never unloaded.
    return std::string(MOFB_PLUGIN_ENTRY_NAME " returned ") + mofb_status_str(status) +
           callback_message(errors_before);
  }
  return "";
}

void load_plugins_once() {
  Plugins& p = plugins();
  const std::lock_guard<std::mutex> lock(p.mutex);
  if (p.loaded) return;
  p.loaded = true;
  for (const std::string& dir : plugin_directories()) {
    for (const std::string& file : plugin_files(dir)) {
      const std::string reason = load_plugin(file);
      if (!reason.empty()) p.failures += "; plugin " + file + " could not be loaded: " + reason;
    }
  }
}

}  // namespace

bool create_registered(mofb_env** out, const std::string& id, const mofb_env_options* opts) {
  const Registration* r = registry().find(id);
  if (r == nullptr) {
    load_plugins_once();
    r = registry().find(id);
  }
  if (r == nullptr) return false;
  const std::uint64_t errors_before = error_count();
  mofb_env* env = nullptr;
  const mofb_status status = r->factory(&env, opts, r->data);
  if (status != MOFB_OK) {
    mofb_env_destroy(env);
    fail(status,
         "the factory of environment '" + id + "' failed" + callback_message(errors_before));
  }
  if (env == nullptr) {
    fail(MOFB_ECALLBACK, "the factory of environment '" + id + "' returned no environment");
  }
  *out = env;
  return true;
}

std::string plugin_failures() {
  load_plugins_once();
  Plugins& p = plugins();
  const std::lock_guard<std::mutex> lock(p.mutex);
  return p.failures;
}

}  // namespace mofb::capi

extern "C" {

mofb_status mofb_env_register(const char* id, mofb_env_factory_fn factory, void* factory_data) {
  return mofb::capi::guarded(__func__, [&] {
    using mofb::capi::fail;
    mofb::capi::require_arg(id, "id");
    if (factory == nullptr) fail(MOFB_EINVAL, "factory is NULL");
    const std::string name = id;
    if (name.empty() || name.size() > 255) fail(MOFB_ERANGE, "id must have 1 to 255 characters");
    for (const char c : name) {
      if (c <= ' ' || c > '~') fail(MOFB_EINVAL, "id '" + name + "' has a non-printable character");
    }
    if (mofb::core::canonical_builtin_id(name) != nullptr || mofb::core::is_maze_id(name)) {
      fail(MOFB_EINVAL, "id '" + name + "' is a built-in environment's");
    }
    auto& registry = mofb::capi::registry();
    const std::lock_guard<std::mutex> lock(registry.mutex);
    for (const auto& r : registry.entries) {
      if (r.id == name) fail(MOFB_EINVAL, "id '" + name + "' is already registered");
    }
    registry.entries.push_back({name, factory, factory_data});
    return MOFB_OK;
  });
}

size_t mofb_env_registered_count(void) {
  mofb::capi::plugin_failures();  // loads the plugins
  auto& registry = mofb::capi::registry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  return registry.entries.size();
}

mofb_status mofb_env_registered_id(const char** out, size_t index) {
  return mofb::capi::guarded(__func__, [&] {
    mofb::capi::require_arg(out, "out");
    mofb::capi::plugin_failures();
    auto& registry = mofb::capi::registry();
    const std::lock_guard<std::mutex> lock(registry.mutex);
    if (index >= registry.entries.size()) {
      mofb::capi::fail(MOFB_ERANGE, "index " + std::to_string(index) + " is out of range [0, " +
                                        std::to_string(registry.entries.size()) + ")");
    }
    *out = registry.entries[index].id.c_str();
    return MOFB_OK;
  });
}

}  // extern "C"
