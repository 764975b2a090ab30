#pragma once
/// @file
/// One YAML document from a text, for the configuration and map readers (docs/robustness.md).
/// yaml-cpp 0.7's LoadAll loops forever on a document that consumes no token (a lone `,` at the
/// top level: each pass yields another null document, the memory grows until the process dies),
/// and its Load ignores everything after the first document. This reader stops at the second
/// document and treats a document that makes no progress as a syntax error.

#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace p3dx::io {

/// The text is not exactly one YAML document. what() is the reason without a file name
/// ("YAML syntax error at line 3: ..." / "a second YAML document at line 9", the line of its
/// `---`); line() is 1-based.
class YamlDocumentError : public std::runtime_error {
 public:
  YamlDocumentError(int line, const std::string& what) : std::runtime_error(what), line_(line) {}
  int line() const noexcept { return line_; }

 private:
  int line_;
};

/// Parses @p text as one YAML document (an empty text gives a null node).
/// @throws YamlDocumentError on a syntax error, on a character no document can start with, and
///         on a second document.
YAML::Node loadOneYamlDocument(const std::string& text);

}  // namespace p3dx::io
