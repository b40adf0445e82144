// run_tool's exit-code mapping (the README's "Exit codes" table) and Args' refusals, on the
// functions themselves; test_tool_contract.py checks every built tool from outside.
#include <catch2/catch.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/tool.hpp"

using namespace fmp::host;

namespace {

// argv from strings (argv[0] is the tool's name).
struct Argv {
  std::vector<std::string> strings;
  std::vector<char*> pointers;
  explicit Argv(std::vector<std::string> s) : strings(std::move(s)) {
    for (auto& x : strings) pointers.push_back(x.data());
  }
  int argc() const { return static_cast<int>(pointers.size()); }
  char** argv() { return pointers.data(); }
};

// Runs run_tool with stdout and stderr captured.
template <class Body>
int run(std::vector<std::string> args, Body&& body, std::string* out = nullptr, std::string* err = nullptr) {
  Argv a(std::move(args));
  std::ostringstream o, e;
  auto* old_out = std::cout.rdbuf(o.rdbuf());
  auto* old_err = std::cerr.rdbuf(e.rdbuf());
  const int rc = run_tool("tool", "usage: tool\n", a.argc(), a.argv(), body);
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  if (out) *out = o.str();
  if (err) *err = e.str();
  return rc;
}

}  // namespace

TEST_CASE("run_tool maps what the body throws to the exit-code table", "[cli]") {
  std::string err;
  CHECK(run({"tool"}, [] { return kExitOk; }) == 0);
  CHECK(run({"tool"}, [] { return kExitBadRow; }) == 1);
  CHECK(run({"tool"}, []() -> int { throw UsageError("bad flag"); }, nullptr, &err) == 64);
  CHECK(err.rfind("tool: bad flag\n", 0) == 0);
  CHECK(run({"tool"}, []() -> int { throw InputError("f.txt: line 3: why"); }, nullptr, &err) == 66);
  CHECK(err == "tool: f.txt: line 3: why\n");
  CHECK(run({"tool"}, []() -> int { throw JobError("bus down"); }) == 2);
  CHECK(run({"tool"}, []() -> int { throw std::logic_error("a bug"); }, nullptr, &err) == 70);
  CHECK(err == "tool: internal error: a bug\n");
  CHECK(run({"tool"}, []() -> int { throw 42; }) == 70);
}

TEST_CASE("run_tool answers --help and --version without running the body", "[cli]") {
  bool ran = false;
  std::string out;
  CHECK(run({"tool", "--x", "1", "--help"}, [&] { ran = true; return 5; }, &out) == 0);
  CHECK(out == "usage: tool\n");
  CHECK(run({"tool", "-h"}, [&] { ran = true; return 5; }) == 0);
  CHECK(run({"tool", "--version"}, [&] { ran = true; return 5; }, &out) == 0);
  CHECK(out == std::string("tool (fmp ") + fmp::version_string + ")\n");
  CHECK_FALSE(ran);
}

TEST_CASE("Args refuses what a tool does not take", "[cli]") {
  auto parse = [](std::vector<std::string> s, std::size_t max_positional = 0) {
    Argv a(std::move(s));
    return Args(a.argc(), a.argv(), 1, {"n", "alpha"}, {"quiet"}, max_positional);
  };
  CHECK_THROWS_AS(parse({"t", "--m", "1"}), UsageError);             // unknown
  CHECK_THROWS_AS(parse({"t", "-n", "1"}), UsageError);              // single dash
  CHECK_THROWS_AS(parse({"t", "--n"}), UsageError);                  // no value
  CHECK_THROWS_AS(parse({"t", "--n", "1", "--n=2"}), UsageError);    // twice
  CHECK_THROWS_AS(parse({"t", "--quiet=yes"}), UsageError);          // a flag with a value
  CHECK_THROWS_AS(parse({"t", "stray"}), UsageError);                // a positional it does not take
  CHECK_THROWS_AS(parse({"t", "a", "b"}, 1), UsageError);            // one too many
  const Args ok = parse({"t", "--n=3", "--alpha", "-0.5", "--quiet", "-1.5"}, 1);
  CHECK(ok.integer("n", 0, 0, 10) == 3);
  CHECK(ok.number("alpha", 0) == -0.5);  // a negative value is a value, not an option
  CHECK(ok.has("quiet"));
  REQUIRE(ok.positional().size() == 1);
  CHECK(ok.positional()[0] == "-1.5");
  CHECK_THROWS_AS(ok.integer("n", 0, 4, 10), UsageError);  // outside the range
  CHECK_THROWS_AS(parse({"t", "--alpha", "nan"}).number("alpha", 0), UsageError);
}
