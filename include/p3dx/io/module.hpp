#pragma once
/// @file
/// Optional parts of a program built as modules (shared objects loaded on first use), so that
/// a program pays for a heavy dependency's libraries at start only when it uses them
/// (docs/performance.md, "Planner, whole process": OMPL's and OpenCV's libraries cost p3plan
/// about 10 ms of dynamic linking at every start).

#include <string>

namespace p3dx::io {

/// Where a module is looked for, in this order: beside an installed program
/// (`<program dir>/../<libdir>/p3dx/<file>`), in the build tree (@p build_path), under the
/// install prefix (`<prefix>/<libdir>/p3dx/<file>`).
struct ModuleLocation {
  std::string file;          ///< e.g. "libp3dx_planning_ompl.so"
  std::string libdir;        ///< the install's library directory relative to its prefix ("lib")
  std::string build_path;    ///< absolute path in the build tree
  std::string install_path;  ///< absolute path under the install prefix
};

/// The address of @p symbol in the module, which is loaded once (never unloaded: the objects
/// it makes and any process-wide state of its libraries live there).
/// @throws std::runtime_error naming @p what, the places looked at and the loader's errors.
void* moduleSymbol(const ModuleLocation& where, const char* symbol, const std::string& what);

}  // namespace p3dx::io
