// SPDX-License-Identifier: Apache-2.0
// media::cli::App over CLI11 (cli_app.h): the only translation unit that includes CLI/CLI.hpp.
#include "cli_app.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

namespace media::cli {

struct App::Impl {
  explicit Impl(std::string description) : app(std::move(description)) {}
  ::CLI::App app;
  std::deque<Option> options;  // stable addresses for the returned references

  Option& keep(::CLI::Option* o) { return options.emplace_back(Option(o)); }
};

Option& Option::range(int lo, int hi) {
  opt_->check(::CLI::Range(lo, hi));
  return *this;
}

// The double checks parse the value themselves: CLI11's Range and PositiveNumber compare with
// < and >, which NaN passes, and print their bounds as 300-digit numbers.  Refused: anything that
// is not a finite number (nan, inf, 1e400) and values outside the bounds.
namespace {
::CLI::Validator finite_number(double lo, double hi, bool lo_open, const std::string& what) {
  return ::CLI::Validator(
      [lo, hi, lo_open, what](std::string& text) -> std::string {
        double v = 0.0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (...) {
          used = 0;
        }
        const bool inside = used == text.size() && std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
        return inside ? std::string() : "'" + text + "' is not " + what;
      },
      what);
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

Option& Option::range(double lo, double hi) {
  opt_->check(finite_number(lo, hi, false, "a finite number in [" + number_text(lo) + ", " + number_text(hi) + "]"));
  return *this;
}

Option& Option::positive() {
  opt_->check(finite_number(0.0, std::numeric_limits<double>::max(), true, "a finite number > 0"));
  return *this;
}

Option& Option::check(std::function<std::string(const std::string&)> fn, std::string name) {
  opt_->check(::CLI::Validator([fn = std::move(fn)](std::string& s) { return fn(s); }, std::move(name)));
  return *this;
}

Option& Option::show_default() {
  opt_->capture_default_str();
  return *this;
}

Option& Option::expected(int n) {
  opt_->expected(n);
  return *this;
}

Option& Option::expected(int lo, int hi) {
  opt_->expected(lo, hi);
  return *this;
}

Option& Option::excludes(Option& other) {
  opt_->excludes(other.opt_);
  return *this;
}

App::App(std::string description) : impl_(std::make_unique<Impl>(std::move(description))) {}
App::~App() = default;

void App::footer(std::string text) { impl_->app.footer(std::move(text)); }

Option& App::option(std::string names, std::string& value, std::string help) {
  return impl_->keep(impl_->app.add_option(std::move(names), value, std::move(help)));
}

Option& App::option(std::string names, int& value, std::string help) {
  return impl_->keep(impl_->app.add_option(std::move(names), value, std::move(help)));
}

Option& App::option(std::string names, double& value, std::string help) {
  return impl_->keep(impl_->app.add_option(std::move(names), value, std::move(help)));
}

Option& App::option(std::string names, std::vector<double>& value, std::string help) {
  return impl_->keep(impl_->app.add_option(std::move(names), value, std::move(help)));
}

Option& App::flag(std::string names, bool& value, std::string help) {
  return impl_->keep(impl_->app.add_flag(std::move(names), value, std::move(help)));
}

std::size_t App::count(std::string_view name) const { return impl_->app.count(std::string(name)); }

ParseOutcome App::parse(int argc, const char* const* argv) {
  try {
    impl_->app.parse(argc, argv);
    return {};
  } catch (const ::CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help (CallForHelp): CLI11 prints the help to stdout
      return {ParseOutcome::Kind::help, impl_->app.exit(e), {}};
    }
    return {ParseOutcome::Kind::error, e.get_exit_code(), e.what()};
  }
}

}  // namespace media::cli
