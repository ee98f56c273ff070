// Finding and loading libisoz_tools.so (tools_module.h).
#include <dlfcn.h>
#include <unistd.h>

#include <climits>

#include "isoz/version.h"
#include "tools_module.h"

namespace isoz::cli {
namespace {

std::string executableFolder() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) return ".";
  const std::string exe(path, std::size_t(n));
  const std::size_t slash = exe.rfind('/');
  return slash == std::string::npos ? "." : exe.substr(0, slash);
}

struct Loaded {
  const ToolsModule* module = nullptr;
  std::string why;
};

Loaded load() {
  const std::string folder = executableFolder();
  // Beside the executable (the build tree), then where `cmake --install`
  // puts it relative to bin/ (ISOZ_TOOLS_MODULE_FROM_BIN, set by CMake).
  const std::string candidates[] = {folder + "/libisoz_tools.so", folder + "/" ISOZ_TOOLS_MODULE_FROM_BIN};
  std::string tried;
  for (const std::string& path : candidates) {
    if (access(path.c_str(), R_OK) != 0) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) return {nullptr, "cannot load the tools module " + path + ": " + dlerror()};
    auto* entry = reinterpret_cast<const ToolsModule* (*)()>(dlsym(handle, "isoz_tools_module"));
    const ToolsModule* m = entry ? entry() : nullptr;
    if (!m) return {nullptr, path + " is not an isoz tools module"};
    if (m->interfaceVersion != kToolsModuleInterface || versionString() != m->isozVersion)
      return {nullptr, path + " is from isoz " + m->isozVersion + ", not this isoz " + versionString() +
                           ": reinstall both from one build"};
    return {m, ""};
  }
  return {nullptr, "the tools module libisoz_tools.so is missing (looked for " + tried + ")"};
}

}  // namespace

const ToolsModule* findToolsModule(std::string* why) {
#ifdef ISOZ_TOOLS_BUILTIN
  if (why) why->clear();
  return isoz_tools_module();  // linked in (sanitizer builds: apps/isoz/CMakeLists.txt)
#endif
  static const Loaded loaded = load();
  if (why) *why = loaded.why;
  return loaded.module;
}

const ToolsModule& toolsModule(const std::string& need) {
  std::string why;
  const ToolsModule* m = findToolsModule(&why);
  if (!m) throw UsageError(need + " needs the tools module: " + why);
  return *m;
}

}  // namespace isoz::cli
