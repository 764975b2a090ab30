#include "p3dx/io/module.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <stdexcept>

namespace p3dx::io {

void* moduleSymbol(const ModuleLocation& where, const char* symbol, const std::string& what) {
  std::string paths[3];
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    std::string dir(exe, static_cast<std::size_t>(n));
    dir.erase(dir.find_last_of('/') + 1);
    paths[0] = dir + "../" + where.libdir + "/p3dx/" + where.file;
  }
  paths[1] = where.build_path;
  paths[2] = where.install_path;
  std::string errors;
  for (const std::string& path : paths) {
    if (path.empty() || access(path.c_str(), R_OK) != 0) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (handle == nullptr) {
      const char* e = dlerror();
      errors += std::string("; ") + (e != nullptr ? e : path);
      continue;
    }
    void* fn = dlsym(handle, symbol);
    if (fn != nullptr) return fn;
    errors += "; " + path + " has no " + symbol;
  }
  throw std::runtime_error(what + " need " + where.file + " (looked beside the program, at " +
                           where.build_path + " and at " + where.install_path + ")" + errors);
}

}  // namespace p3dx::io
