#pragma once
/// @file
/// Private helper of the config loader: reads the keys of one YAML map, checks types and
/// ranges, and reports every problem as a ConfigError naming the full key path and the value.

#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "p3dx/daemon/config_error.hpp"

namespace p3dx::daemon::detail {

/// The text of a scalar or a flow-style rendering of any node, for error messages.
std::string render(const YAML::Node& node);
/// A number as a user would write it (%g: 0.3, not 0.29999999999999999).
std::string formatNumber(double value);

/// One YAML map under a dotted path. Each accessor marks its key as known; finish() rejects
/// the keys nobody asked for. Absent keys leave the output (the default) untouched.
class Section {
 public:
  /// @throws ConfigError when `node` is neither a map nor null/absent.
  Section(const YAML::Node& node, std::string path);

  const std::string& path() const { return path_; }
  /// Full dotted path of a key of this section.
  std::string keyPath(const std::string& key) const;
  bool has(const std::string& key);

  void number(const std::string& key, double& out, double lo, double hi);
  void integer(const std::string& key, int& out, int lo, int hi);
  void flag(const std::string& key, bool& out);
  void text(const std::string& key, std::string& out);
  /// A list of exactly `n` numbers (n = 0: any length >= 1).
  void numbers(const std::string& key, std::vector<double>& out, std::size_t n);
  /// One of a fixed set of names.
  template <class E>
  void choice(const std::string& key, E& out, const std::vector<std::pair<std::string, E>>& opts) {
    const YAML::Node n = take(key);
    if (!n) return;
    const std::string value = n.IsScalar() ? n.Scalar() : render(n);
    std::string names;
    for (const auto& [name, e] : opts) {
      if (n.IsScalar() && name == value) {
        out = e;
        return;
      }
      names += (names.empty() ? "" : "|") + name;
    }
    fail(key, "'" + value + "' is not one of " + names);
  }
  /// A sub-map (absent: an empty section).
  Section child(const std::string& key);
  /// The raw node of a key (marked known); null when absent.
  YAML::Node take(const std::string& key);
  /// @throws ConfigError naming the first key that no accessor asked for.
  void finish() const;
  /// @throws ConfigError "<path>.<key>: <what>".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> known_;
};

}  // namespace p3dx::daemon::detail
