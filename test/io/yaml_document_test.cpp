// One YAML document from a text: a syntax error, a token no document can start with and a
// second document are errors with the line; the first document is what is returned.

#include "p3dx/io/yaml_document.hpp"

#include <string>

#include <gtest/gtest.h>

namespace {

using p3dx::io::loadOneYamlDocument;
using p3dx::io::YamlDocumentError;

std::string errorOf(const std::string& text) {
  try {
    loadOneYamlDocument(text);
  } catch (const YamlDocumentError& e) {
    return std::to_string(e.line()) + ": " + e.what();
  }
  return "accepted";
}

TEST(YamlDocument, OneDocumentIsReturned) {
  const YAML::Node n = loadOneYamlDocument("a: 1\nb: [2, 3]\n");
  ASSERT_TRUE(n.IsMap());
  EXPECT_EQ(n["a"].as<int>(), 1);
  EXPECT_EQ(n["b"].size(), 2u);
  EXPECT_TRUE(loadOneYamlDocument("---\na: 1\n...\n").IsMap());
  EXPECT_TRUE(loadOneYamlDocument("").IsNull());
  EXPECT_TRUE(loadOneYamlDocument("# only a comment\n").IsNull());
}

TEST(YamlDocument, ASecondDocumentIsRefusedWithItsLine) {
  EXPECT_EQ(errorOf("a: 1\n---\nb: 2\n"), "2: a second YAML document at line 2");
}

TEST(YamlDocument, ASyntaxErrorNamesTheLine) {
  EXPECT_EQ(errorOf("a: 1\nb: [\n").rfind("3: YAML syntax error at line 3", 0), 0u)
      << errorOf("a: 1\nb: [\n");
}

// yaml-cpp 0.7's LoadAll never returned on these (each pass a new null document, the memory
// growing without bound): found by fuzzing the configuration reader. Before the fix this test
// hung until ctest's timeout.
TEST(YamlDocument, ATokenNoDocumentStartsWithIsAnErrorNotAHang) {
  EXPECT_EQ(errorOf(","), "1: YAML syntax error at line 1: unexpected ','");
  EXPECT_EQ(errorOf("  ,\n"), "1: YAML syntax error at line 1: unexpected ','");
  EXPECT_EQ(errorOf("---\n,\n"), "2: YAML syntax error at line 2: unexpected ','");
  EXPECT_EQ(errorOf("- 1\n,\n"), "2: YAML syntax error at line 2: unexpected ','");
}

}  // namespace
