// tests/test_source_fingerprint.cpp — the comment-free fingerprint behind watch's "0 compiles"
// answer to a comment-only edit: comments and blank lines do not count, every token, its line
// order and its column do, and text it cannot judge safely is refused (the full path runs).
#include <catch2/catch.hpp>

#include "build_tools/source_fingerprint.h"
#include "tests/build_test_helpers.h"

namespace tileshade::build {
namespace {

std::string clean(const std::string& text) {
  std::string out;
  REQUIRE(commentFreeText(text, &out));
  return out;
}

bool judged(const std::string& text) {
  std::string out;
  return commentFreeText(text, &out);
}

}  // namespace

TEST_CASE("fingerprint: comments become blanks of their width and blank lines vanish") {
  // Written out by hand: each comment byte a space, the whitespace-only lines dropped.
  CHECK(clean("int a; /* x */ int b;\n\n// only a comment\nint c; // tail\n") == "int a;         int b;\nint c;\n");
  CHECK(clean("a/**/b\n") == "a    b\n");  // a comment still separates two tokens
  CHECK(clean("x /* two\nlines */ y\n") == "x\n         y\n");  // the line break and y's column stay
}

TEST_CASE("fingerprint: string and character literals and #include <...> names are kept verbatim") {
  CHECK(clean("const char* s = \"/* not a comment */\";\n") == "const char* s = \"/* not a comment */\";\n");
  CHECK(clean("char c = '\"'; // q\n") == "char c = '\"';\n");
  CHECK(clean("#include <a//b.h> // tail\n") == "#include <a//b.h>\n");
  CHECK(clean("#include <a//b.h>\n") != clean("#include <a//c.h>\n"));
}

TEST_CASE("fingerprint: a token, a token's column or a line break changes the text") {
  CHECK(clean("#define TS_BIAS 0.01\n") != clean("#define TS_BIAS 0.02\n"));
  CHECK(clean("if (a)\n  b();\n  c();\n") != clean("if (a)\n  b();\nc();\n"));  // -Wmisleading-indentation reads columns
  CHECK(clean("int a; int b;\n") != clean("int a;\nint b;\n"));
  // A splice is kept: a blank line after a continued line is not dropped.
  CHECK(clean("#define A 1 \\\n\nint x;\n") == "#define A 1 \\\n\nint x;\n");
}

TEST_CASE("fingerprint: what could change a compile through lines or warnings is refused") {
  CHECK_FALSE(judged("int l = __LINE__;\n"));
  CHECK_FALSE(judged("int l = __builtin_LINE();\n"));
  CHECK_FALSE(judged("int t = 1 ?" "?/\n;\n"));           // a trigraph (split here for C++)
  CHECK_FALSE(judged("/* a /* nested */\n"));             // -Wcomment
  CHECK_FALSE(judged("// continued \\\nint x;\n"));       // -Wcomment: the next line is comment
  CHECK_FALSE(judged("int x; \\ \nint y;\n"));            // backslash, blank, newline
  CHECK_FALSE(judged("/* unterminated\n"));
  CHECK_FALSE(judged("const char* s = \"open\n"));
  CHECK_FALSE(judged("# /**/ include <a//b.h>\n"));       // a name that was not read as a header name
  CHECK_FALSE(judged("int x; // \xff\xfe\n"));            // invalid UTF-8 in a comment
  CHECK(judged("int x; // caf\xc3\xa9\n"));               // valid UTF-8 is fine
}

TEST_CASE("fingerprint: the master shader with a comment appended keeps its fingerprint, an edited constant changes it") {
  const std::string root = test::shaderCopy("fingerprint");
  const std::string consts = root + "/master_shader/shading_constants.h";
  const std::vector<std::string> files = {root + "/master_shader/master_shader.c", consts};
  uint64_t original = 0, commented = 0, edited = 0;
  REQUIRE(sourceFingerprint(files, &original));
  const std::string text = test::readText(consts);
  test::writeText(consts, text + "\n/* a comment only */\n\n");
  REQUIRE(sourceFingerprint(files, &commented));
  CHECK(commented == original);
  const size_t at = text.find("#define TS_ATT_BIAS 0.01");
  REQUIRE(at != std::string::npos);
  std::string changed = text;
  changed.replace(at, 24, "#define TS_ATT_BIAS 0.02");
  test::writeText(consts, changed);
  REQUIRE(sourceFingerprint(files, &edited));
  CHECK(edited != original);
}

}  // namespace tileshade::build
