#include "learned/plugin/torch_plugin.h"

#include <dlfcn.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace twoview {
namespace {

std::atomic<bool> g_loaded{false};

#ifdef TWOVIEW_HAVE_TORCH
#ifndef TWOVIEW_TORCH_PLUGIN_FILE
#define TWOVIEW_TORCH_PLUGIN_FILE "libtwoview_torch.so"
#endif

// The plugin sits beside this library (build/lib, or PREFIX/lib when installed).
std::string PluginPath() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&PluginPath), &info) && info.dli_fname) {
    std::error_code ec;
    const std::filesystem::path lib = std::filesystem::canonical(info.dli_fname, ec);
    if (!ec) return (lib.parent_path() / TWOVIEW_TORCH_PLUGIN_FILE).string();
  }
  return TWOVIEW_TORCH_PLUGIN_FILE;  // the loader's search path
}

// The table, or the reason it could not be loaded (empty when loaded).
struct Loaded {
  const TorchPlugin* table = nullptr;
  std::string error;
};

Loaded Load() {
  Loaded out;
  const std::string path = PluginPath();
  // RTLD_GLOBAL: libtorch's own plugins (custom operators) resolve against the symbols loaded.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!handle) {
    const char* e = dlerror();
    out.error = "cannot load the libtorch plugin " + path + " (" + (e ? e : "unknown error") + ")";
    return out;
  }
  using Entry = const TorchPlugin* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, "twoview_torch_plugin"));
  const TorchPlugin* table = entry ? entry() : nullptr;
  if (!table || table->abi != kTorchPluginAbi) {
    out.error = "the libtorch plugin " + path + " is not this build's (no or another plugin table)";
    return out;
  }
  out.table = table;
  g_loaded = true;
  return out;
}
#endif

}  // namespace

const TorchPlugin& GetTorchPlugin(const std::string& what) {
#ifdef TWOVIEW_HAVE_TORCH
  static const Loaded loaded = Load();  // once, thread-safe; never unloaded
  if (!loaded.table) throw std::invalid_argument(what + ": " + loaded.error);
  return *loaded.table;
#else
  throw std::invalid_argument(what +
                              ": twoview was built without libtorch, so TorchScript models are "
                              "unavailable (install libtorch-dev and configure with "
                              "-DTWOVIEW_WITH_TORCH=ON)");
#endif
}

bool TorchPluginLoaded() { return g_loaded; }

}  // namespace twoview
