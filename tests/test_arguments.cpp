// tests/test_arguments.cpp — the one option parser of tileshade and tileshade-build (command_line/arguments.h).
#include <catch2/catch.hpp>

#include "command_line/arguments.h"
#include "command_line/closest_name.h"

using tileshade::command_line::Arguments;
using tileshade::command_line::CommandSpec;

namespace {

CommandSpec spec() {
  CommandSpec s{"demo", "tileshade demo [options] [FILE]", "A demo command.",
                {{"out", "F", "output file"},
                 {"json", "", "print JSON"},
                 {"jobs", "N", "parallel jobs", 'j'},
                 {"profile", "SCENE...", "scenes", 0, true}},
                0, 1};
  return s;
}

bool parse(Arguments* a, std::vector<std::string> argv, std::string* err) { return a->parse(spec(), argv, err); }

}  // namespace

TEST_CASE("arguments: long options take a value after a space or an equals sign", "[args]") {
  Arguments a;
  std::string err;
  REQUIRE(parse(&a, {"--out", "x.exr"}, &err));
  CHECK(a.get("out") == "x.exr");
  Arguments b;
  REQUIRE(parse(&b, {"--out=y.exr"}, &err));
  CHECK(b.get("out") == "y.exr");
}

TEST_CASE("arguments: a short option takes '-j 3' and '-j3'", "[args]") {
  Arguments a, b;
  std::string err;
  REQUIRE(parse(&a, {"-j", "3"}, &err));
  REQUIRE(parse(&b, {"-j7"}, &err));
  long long n = 0;
  REQUIRE(a.getInt("jobs", 1, 64, 1, &n, &err));
  CHECK(n == 3);
  REQUIRE(b.getInt("jobs", 1, 64, 1, &n, &err));
  CHECK(n == 7);
}

TEST_CASE("arguments: a repeated option keeps every value and get() returns the last", "[args]") {
  Arguments a;
  std::string err;
  REQUIRE(parse(&a, {"--out", "a", "--out", "b"}, &err));
  CHECK(a.get("out") == "b");
  CHECK(a.all("out") == std::vector<std::string>{"a", "b"});
}

TEST_CASE("arguments: a greedy option takes the following non-option words", "[args]") {
  Arguments a;
  std::string err;
  REQUIRE(parse(&a, {"--profile", "default", "dir1", "--json"}, &err));
  CHECK(a.all("profile") == std::vector<std::string>{"default", "dir1"});
  CHECK(a.has("json"));
  CHECK(a.positionals().empty());
}

TEST_CASE("arguments: an option never takes the next option as its value", "[args]") {
  Arguments a;
  std::string err;
  CHECK_FALSE(parse(&a, {"--out", "--help"}, &err));
  CHECK(err.find("needs a value") != std::string::npos);
  Arguments b;
  REQUIRE(parse(&b, {"--out=--odd-name"}, &err));
  CHECK(b.get("out") == "--odd-name");
}

TEST_CASE("arguments: unknown options, flag values and extra positionals are errors naming the command", "[args]") {
  std::string err;
  Arguments a;
  CHECK_FALSE(parse(&a, {"--frobs"}, &err));
  CHECK(err.find("--frobs") != std::string::npos);
  CHECK(err.find("tileshade demo --help") != std::string::npos);
  Arguments b;
  CHECK_FALSE(parse(&b, {"--json=1"}, &err));
  CHECK(err.find("takes no value") != std::string::npos);
  Arguments c;
  CHECK_FALSE(parse(&c, {"a", "b"}, &err));
  CHECK(err.find("got 2") != std::string::npos);
  Arguments d;
  CHECK_FALSE(parse(&d, {"-x"}, &err));
  CHECK(err.find("-x") != std::string::npos);
}

TEST_CASE("arguments: integers outside their range or malformed are refused with the range", "[args]") {
  std::string err;
  long long n = 0;
  for (const char* bad : {"0", "65", "3x", "", "99999999999999999999"}) {
    Arguments a;
    REQUIRE(parse(&a, {std::string("--jobs=") + bad}, &err));
    CHECK_FALSE(a.getInt("jobs", 1, 64, 1, &n, &err));
    CHECK(err.find("[1, 64]") != std::string::npos);
  }
}

TEST_CASE("arguments: --help stops parsing, and the help lists every option with its short name", "[args]") {
  Arguments a;
  std::string err;
  REQUIRE(parse(&a, {"--help", "--frobs"}, &err));
  CHECK(a.wantsHelp());
  const std::string h = tileshade::command_line::helpText(spec());
  for (const char* s : {"usage: tileshade demo", "--out F", "--json", "-j, --jobs N", "--profile SCENE...", "-h, --help"})
    CHECK(h.find(s) != std::string::npos);
}

TEST_CASE("closestName finds a typo's intended name: one substitution, insertion, deletion or neighbour swap", "[args]") {
  using tileshade::command_line::closestName;
  const std::vector<std::string> names = {"frames", "repeat", "intensity", "lobe-skip", "point"};
  CHECK(closestName("frmes", names) == "frames");        // a deletion
  CHECK(closestName("reepeat", names) == "repeat");      // an insertion
  CHECK(closestName("intensty", names) == "intensity");  // a deletion in a long word
  CHECK(closestName("lobeskip", names) == "lobe-skip");
  CHECK(closestName("pxxxt", names) == "");              // three substitutions in a 5-letter word: too far
  CHECK(closestName("piont", names) == "point");         // one neighbour swap
  CHECK(closestName("POINT", names) == "point");         // only the case differs: the right spelling
  CHECK(closestName("point", names) == "");              // a name itself is no typo
  CHECK(closestName("Pont", names) == "point");
  CHECK(closestName("xyz", names) == "");                // nothing near
  CHECK(closestName("", names) == "");
}

TEST_CASE("closestName: the nearest candidate wins, the first one on a tie, and no candidate is no suggestion", "[args]") {
  using tileshade::command_line::closestName;
  CHECK(closestName("cat", {"cot", "cut"}) == "cot");
  CHECK(closestName("cat", {"cxx", "cats"}) == "cats");
  CHECK(closestName("cat", {}) == "");
  CHECK(tileshade::command_line::didYouMean("frmes", {"frames"}, "--", "") == " (did you mean --frames?)");
  CHECK(tileshade::command_line::didYouMean("zzzzzz", {"frames"}).empty());
}
