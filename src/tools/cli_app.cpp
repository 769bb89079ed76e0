// media::cli::App over CLI11 (cli_app.h): the only translation unit that includes CLI/CLI.hpp.
#include "cli_app.h"

#include <CLI/CLI.hpp>
#include <deque>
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

Option& Option::range(double lo, double hi) {
  opt_->check(::CLI::Range(lo, hi));
  return *this;
}

Option& Option::positive() {
  opt_->check(::CLI::PositiveNumber);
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
