// SPDX-License-Identifier: Apache-2.0
// The command-line front end of the polyvol CLIs (polyvol-media, -preview, -bake, -fit,
// -shadergen, -render): declared options bound to variables, --help, and usage errors returned
// (never printed or exited on) so that each tool prints its own one-line message.
//
// A thin facade over CLI11 (Debian's 2.1 is header-only): the parser is compiled once, in
// cli_app.cpp, instead of in every tool's main — each main that included CLI/CLI.hpp spent
// ~10 s of its ~15 s compile (g++ -O3; ~25 s under ASan + UBSan) generating CLI11's code.
// Behaviour is CLI11's: the same option syntax, validators, help text and error messages.
#ifndef POLYVOL_SRC_TOOLS_CLI_APP_H
#define POLYVOL_SRC_TOOLS_CLI_APP_H

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class Option;
}

namespace media::cli {

// One declared option; the setters return *this to chain (app.option(...).range(1, 4)).
class Option {
 public:
  Option& range(int lo, int hi);        // lo ≤ value ≤ hi
  Option& range(double lo, double hi);  // lo ≤ value ≤ hi, finite (NaN, ±inf refused)
  Option& positive();                   // value > 0, finite (NaN, inf refused)
  // A custom check: returns "" when the text is valid, else the message (CLI11 Validator).
  Option& check(std::function<std::string(const std::string&)> fn, std::string name);
  Option& show_default();               // print the bound variable's initial value in --help
  Option& expected(int n);              // takes exactly n values (vector options)
  Option& expected(int lo, int hi);     // takes lo..hi values (0, 1: the value is optional)
  Option& excludes(Option& other);      // may not be given together with `other`

 private:
  friend class App;
  explicit Option(::CLI::Option* o) : opt_(o) {}
  ::CLI::Option* opt_;
};

// What parse() found.  run: go on with the bound variables.  help: --help was printed to stdout
// (exit with exit_code, 0).  error: a usage error; `message` is CLI11's (may span lines: callers
// print it with one_line), exit_code CLI11's (non-zero); nothing was printed.
struct ParseOutcome {
  enum class Kind { run, help, error };
  Kind kind = Kind::run;
  int exit_code = 0;
  std::string message;
};

class App {
 public:
  explicit App(std::string description);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  void footer(std::string text);
  // `names`: CLI11 spelling, e.g. "--quiet,-q".
  Option& option(std::string names, std::string& value, std::string help);
  Option& option(std::string names, int& value, std::string help);
  Option& option(std::string names, double& value, std::string help);
  Option& option(std::string names, std::vector<double>& value, std::string help);
  Option& flag(std::string names, bool& value, std::string help);

  // How many times the option was given (after parse).
  std::size_t count(std::string_view name) const;

  ParseOutcome parse(int argc, const char* const* argv);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace media::cli

#endif  // POLYVOL_SRC_TOOLS_CLI_APP_H
