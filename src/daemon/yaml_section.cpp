#include "yaml_section.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace p3dx::daemon::detail {

std::string render(const YAML::Node& node) {
  if (!node || node.IsNull()) return "null";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

namespace {

bool parseDouble(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return std::isfinite(out);
}

}  // namespace

Section::Section(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError((path_.empty() ? std::string("config") : path_) + ": " + render(node_) +
                      " is not a map of keys");
  }
}

std::string Section::keyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void Section::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(keyPath(key) + ": " + what);
}

YAML::Node Section::take(const std::string& key) {
  known_.push_back(key);
  // Absent and null keys both read as an undefined node (false in a boolean context); const
  // access so that looking up a missing key does not add it.
  const YAML::Node& map = node_;
  if (!map || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node n = map[key];
  if (!n || n.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return n;
}

bool Section::has(const std::string& key) {
  const YAML::Node& map = node_;
  if (!map || !map.IsMap()) return false;
  const YAML::Node n = map[key];
  return n && !n.IsNull();
}

void Section::number(const std::string& key, double& out, double lo, double hi) {
  const YAML::Node n = take(key);
  if (!n) return;
  double v = 0.0;
  if (!parseDouble(n, v)) fail(key, "'" + render(n) + "' is not a number");
  if (v < lo || v > hi) {
    fail(key, render(n) + " is out of range [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
  }
  out = v;
}

void Section::integer(const std::string& key, int& out, int lo, int hi) {
  const YAML::Node n = take(key);
  if (!n) return;
  double v = 0.0;
  if (!parseDouble(n, v) || v != std::floor(v) || std::fabs(v) > 2e9) {
    fail(key, "'" + render(n) + "' is not an integer");
  }
  if (v < lo || v > hi) {
    fail(key,
         render(n) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  out = static_cast<int>(v);
}

void Section::flag(const std::string& key, bool& out) {
  const YAML::Node n = take(key);
  if (!n) return;
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "true" || s == "True" || s == "yes" || s == "on") {
    out = true;
  } else if (s == "false" || s == "False" || s == "no" || s == "off") {
    out = false;
  } else {
    fail(key, "'" + render(n) + "' is not a boolean (true|false)");
  }
}

void Section::text(const std::string& key, std::string& out) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsScalar() || n.Scalar().empty()) fail(key, "'" + render(n) + "' is not a string");
  out = n.Scalar();
}

void Section::numbers(const std::string& key, std::vector<double>& out, std::size_t n) {
  const YAML::Node node = take(key);
  if (!node) return;
  const std::string want =
      n == 0 ? "a list of numbers" : "a list of " + std::to_string(n) + " numbers";
  if (!node.IsSequence() || (n != 0 && node.size() != n) || node.size() == 0) {
    fail(key, render(node) + " is not " + want);
  }
  std::vector<double> values;
  for (const auto& item : node) {
    double v = 0.0;
    if (!parseDouble(item, v)) fail(key, render(node) + " is not " + want);
    values.push_back(v);
  }
  out = values;
}

Section Section::child(const std::string& key) {
  const YAML::Node n = take(key);
  return Section(n, keyPath(key));
}

void Section::finish() const {
  if (!node_ || !node_.IsMap()) return;
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : render(kv.first);
    // yaml-cpp keeps the first of two equal keys silently; a user means one of them.
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) fail(key, "duplicate key");
    seen.push_back(key);
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      fail(key, "unknown key");
    }
  }
}

}  // namespace p3dx::daemon::detail
