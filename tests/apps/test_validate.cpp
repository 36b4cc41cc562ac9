// `fourd validate`: case selection, the table, summary.json and the exit status.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

#include "apps/validate.h"
#include "core/error.h"
#include "tests/support/scenes.h"

using namespace fourd;
using Catch::Matchers::Contains;

TEST_CASE("fourd validate runs the named case, prints PASS per figure and writes summary.json", "[apps]") {
  const auto dir = test::temp_dir("validate_one");
  std::ostringstream out;
  const int rc = apps::run_validation({"mdem.uniaxial"}, dir.string(), out);
  CHECK(rc == 0);
  CHECK_THAT(out.str(), Contains("compaction, worst column") && Contains("PASS") && Contains("1 of 1 cases passed"));
  std::ifstream f(dir / "summary.json");
  REQUIRE(f.good());
  const nlohmann::json j = nlohmann::json::parse(f);
  CHECK(j["pass"] == true);
  REQUIRE(j["cases"].size() == 1);
  CHECK(j["cases"][0]["name"] == "mdem.uniaxial");
  CHECK(j["cases"][0]["figures"][0]["pass"] == true);
  CHECK(j["cases"][0]["figures"][0]["reference"].get<double>() > 0);
}

TEST_CASE("fourd validate refuses an unknown case before writing anything, listing the known ones", "[apps]") {
  const auto dir = test::temp_dir("validate_unknown") / "out";
  std::ostringstream out;
  REQUIRE_THROWS_WITH(apps::run_validation({"mdem.nope"}, dir.string(), out),
                      Contains("no case \"mdem.nope\"") && Contains("mdem.explicit_vs_fem"));
  CHECK_FALSE(std::filesystem::exists(dir));
  // The command line: exit 1, and --list names every case.
  const std::string log = (dir.parent_path() / "log.txt").string();
  CHECK(WEXITSTATUS(std::system((std::string(FOURD_BINARY) + " validate mdem.nope > " + log + " 2>&1").c_str())) == 1);
  CHECK(WEXITSTATUS(std::system((std::string(FOURD_BINARY) + " validate --list > " + log).c_str())) == 0);
  std::ifstream f(log);
  const std::string listed((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (const auto& c : apps::all_validation_cases()) CHECK_THAT(listed, Contains(c.name));
}

TEST_CASE("a validation case that throws fails alone: the others run and summary.json is written", "[apps]") {
  const auto dir = test::temp_dir("validate_throw");
  using validation::Compare;
  const std::vector<validation::Case> cases{
      {"t.throws", "throws", []() -> validation::Result { throw NumericalError("did not converge"); }},
      {"t.passes", "passes", [] {
         validation::Result r;
         r.figures.push_back({"x", 1.0, 1.0, 0.0, Compare::absolute, "1"});
         r.plots.push_back({"line", "a line", "x", "y", {{"y = 2 x", {0.0, 1.0}, {0.0, 2.0}}}});
         return r;
       }}};
  std::ostringstream out;
  CHECK(apps::run_cases(cases, dir.string(), out) == 1);
  CHECK_THAT(out.str(), Contains("the case stopped: did not converge") && Contains("1 of 2 cases passed"));
  std::ifstream f(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  CHECK(j["pass"] == false);
  CHECK(j["cases"][0]["pass"] == false);
  CHECK(j["cases"][1]["pass"] == true);
  CHECK(j["cases"][1]["plots"][0] == "t_passes_line.png");
  CHECK(std::filesystem::file_size(dir / "t_passes_line.png") > 1000);
}

TEST_CASE("command-line usage errors exit 1, --help and --version 0", "[apps]") {
  const auto dir = test::temp_dir("cli_exit");
  const std::string log = (dir / "log.txt").string();
  auto rc = [&](const std::string& args) {
    return WEXITSTATUS(std::system((std::string(FOURD_BINARY) + " " + args + " > " + log + " 2>&1").c_str()));
  };
  CHECK(rc("bogus") == 1);                                  // unknown subcommand (CLI11: 106)
  CHECK(rc("run") == 1);                                    // missing SCENE
  CHECK(rc("timeshift a.sgy b.sgy --out x --window abc") == 1);  // not a number (CLI11: 104)
  CHECK(rc("--help") == 0);
  CHECK(rc("--version") == 0);
  std::ifstream f(log);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Contains("fourd 0."));
}
