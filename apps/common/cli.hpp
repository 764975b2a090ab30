#pragma once
// What every p3dx program does with its command line: --help and --version print to stdout and
// exit 0; a usage error is one line on stderr, "PROGRAM: what is wrong", and exit 2.

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "p3dx/version.hpp"

namespace p3dx::apps {

/// Exit status of a usage error.
inline constexpr int kExitUsage = 2;

/// True when @p text is one finite number and nothing else ("nan", "inf" and "1x" are not), its
/// value then in @p value: what an option's validator checks before CLI11 converts the text.
inline bool parseFiniteNumber(const std::string& text, double& value) {
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && std::isfinite(value);
}

/// Adds --version ("PROGRAM VERSION") to @p app.
inline void addVersion(CLI::App& app, const std::string& program) {
  app.set_version_flag("--version", program + " " + P3DX_VERSION, "print the version and exit");
}

/// Parses; returns -1 to go on, or the status to exit with (0: help or version printed).
inline int parseCommandLine(CLI::App& app, const std::string& program, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << program << ": " << e.what() << " (try --help)\n";
    return kExitUsage;
  }
  return -1;
}

}  // namespace p3dx::apps
