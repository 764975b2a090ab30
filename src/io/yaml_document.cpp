#include "p3dx/io/yaml_document.hpp"

#include <sstream>
#include <string>

#include <yaml-cpp/eventhandler.h>

namespace p3dx::io {
namespace {

// Remembers where each document starts; the nodes themselves are built by YAML::Load.
class DocumentStarts final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { last = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  YAML::Mark last;
};

}  // namespace

YAML::Node loadOneYamlDocument(const std::string& text) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts starts;
    if (!parser.HandleNextDocument(starts)) return YAML::Node();
    const YAML::Mark first = starts.last;
    if (parser.HandleNextDocument(starts)) {
      const YAML::Mark second = starts.last;
      const int line = second.line + 1;
      // A document that consumed nothing starts where the one before did: a token no node can
      // begin with (LoadAll spins there). The first may be one, or the second after a good one.
      const bool stuck = second.pos == first.pos ||
                         (parser.HandleNextDocument(starts) && starts.last.pos == second.pos);
      if (stuck) {
        const auto at = static_cast<std::size_t>(second.pos);
        const char c = at < text.size() ? text[at] : '?';
        throw YamlDocumentError(line, "YAML syntax error at line " + std::to_string(line) +
                                          ": unexpected '" + std::string(1, c) + "'");
      }
      throw YamlDocumentError(line, "a second YAML document at line " + std::to_string(line));
    }
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.line + 1;
    throw YamlDocumentError(line,
                            "YAML syntax error at line " + std::to_string(line) + ": " + e.msg);
  }
}

}  // namespace p3dx::io
