#ifndef KINTRAJ_EXAMPLES_COMMON_CLI_HPP
#define KINTRAJ_EXAMPLES_COMMON_CLI_HPP

/// \file
/// The command-line layer every kintraj program shares (CLI11; a dependency of the programs
/// only, never of include/kintraj).  It gives all of them the same behaviour:
///   - `-h/--help` prints every option with its default and an example command, exit 0;
///     subcommands have their own `--help`;
///   - `--version` prints "<program> <version>" (kintraj/version.hpp), exit 0;
///   - `--opt value` and `--opt=value`; an unknown option, a bad value or a missing required
///     option is a usage error: one line "<program>: <message naming the option>", exit 2;
///   - a runtime error (a file that cannot be read, ...) is one line, exit 1;
///   - renamed options keep their old spelling as a hidden alias that warns once;
///   - an option given twice takes its last value.
/// Validators check every value before any work (README.md, "Options").

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include <kintraj/core/error.hpp>
#include <kintraj/flow/solver_parameters.hpp>
#include <kintraj/opencv/threads.hpp>
#include <kintraj/version.hpp>

namespace kintraj::cli {

/// A usage error found after parsing (options that contradict each other): exit 2.
struct usage_error : invalid_argument {
  using invalid_argument::invalid_argument;
};

/// An old option spelling and the option that replaced it.
struct alias {
  std::string old_name, new_name;
};

/// Sets up `app` the kintraj way: defaults shown in the help, `--version`, the example
/// command(s) as the footer.  `examples` holds one command per line, without indentation.
/// Called first thing in `main`, it also puts OpenCV's parallel loops on OpenMP's threads
/// (`run_opencv_on_openmp`: one pool for the solver and OpenCV, docs/performance.md).
inline void setup(CLI::App& app, const std::string& examples) {
  run_opencv_on_openmp();
  // An option given twice takes its last value, so a script can append an override.
  app.option_defaults()->always_capture_default()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.set_version_flag("--version", app.get_name() + " " + version_string, "Print the program name and version, then exit");
  std::string footer = "Example:";
  std::string line;
  for (const char c : examples + "\n") {
    if (c != '\n') {
      line += c;
    } else if (!line.empty()) {
      footer += "\n  " + line;
      line.clear();
    }
  }
  app.footer(footer);
  app.get_formatter()->column_width(36);
}

/// The same footer for a subcommand (its own example).
inline void set_example(CLI::App& sub, const std::string& example) { sub.footer("Example:\n  " + example); }

/// A validator from a library parse function (`flow::preset_from_string`, ...): the value is
/// accepted when `parse` does not throw, else the library's message (which lists the valid
/// names) is the error.  `names` is shown in the help, e.g. "{fast,realtime,balanced,accurate}".
template <class Parse>
CLI::Validator parsed_by(Parse parse, std::string names) {
  return CLI::Validator(
      [parse](std::string& s) -> std::string {
        try {
          parse(s);
          return {};
        } catch (const std::exception& e) {
          return e.what();
        }
      },
      std::move(names));
}

/// `{a,b,c}` from the library's `to_string` over every enumerator.
template <class Enum, class ToString>
std::string names_of(std::initializer_list<Enum> values, ToString to_string) {
  std::string s = "{";
  for (const Enum v : values) s += (s.size() > 1 ? "," : "") + std::string(to_string(v));
  return s + "}";
}

/// One of the listed words ("on"/"off", ...); the error lists them.
inline CLI::Validator one_of(std::vector<std::string> words) {
  std::string names = "{";
  for (const auto& w : words) names += (names.size() > 1 ? "," : "") + w;
  names += "}";
  return CLI::Validator(
      [words, names](std::string& s) -> std::string {
        for (const auto& w : words)
          if (s == w) return {};
        return "'" + s + "' is not one of " + names;
      },
      names);
}

/// "on" or "off", the values of every switch option (--strict, --static-camera, ...).
inline CLI::Validator on_off_values() { return one_of({"on", "off"}); }

/// The switch a text checked by `on_off_values` holds: true for "on", false for "off".
inline bool on_off(std::string_view text) { return text == "on"; }

/// The finite number the whole of `s` spells (std::strtod: "2.5", "-1e3"); nullopt for an
/// empty text, trailing characters, NaN and infinities (an overflowing "1e999" among them).
inline std::optional<double> finite_number(const std::string& s) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(x)) return std::nullopt;
  return x;
}

/// The decimal integer the whole of `s` spells (std::strtoll, base 10); nullopt for "2.5",
/// "1e3", "0x10", an empty text and values beyond long long.
inline std::optional<long long> decimal_integer(const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE) return std::nullopt;
  return v;
}

/// A finite number in [lo, hi] (NaN and infinities refused; CLI::Range lets NaN through).
inline CLI::Validator in_range(double lo, double hi, std::string what = "") {
  if (what.empty()) {
    char b[96];
    std::snprintf(b, sizeof b, "in [%g, %g]", lo, hi);
    what = b;
  }
  return CLI::Validator(
      [lo, hi, what](std::string& s) -> std::string {
        const auto x = finite_number(s);
        if (!x) return "'" + s + "' is not a finite number";
        if (*x < lo || *x > hi) return "'" + s + "' is not " + what;
        return {};
      },
      "");
}

/// A decimal integer in [lo, hi]: "2.5", "1e3" and "0x10" are refused, not rounded.
inline CLI::Validator integer(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        const auto v = decimal_integer(s);
        if (!v) return "'" + s + "' is not an integer";
        if (*v < lo || *v > hi) return "'" + s + "' is not in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        return {};
      },
      "");
}

/// A finite number > 0.
inline CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const auto x = finite_number(s);
        if (!x) return "'" + s + "' is not a finite number";
        if (!(*x > 0)) return "must be positive, got '" + s + "'";
        return {};
      },
      "");
}

/// A finite number >= 0.
inline CLI::Validator non_negative() { return in_range(0, HUGE_VAL, ">= 0"); }

/// An existing regular file; the error is "<path>: <what> not found" (or "is a folder").
inline CLI::Validator existing_file(std::string what = "file") {
  return CLI::Validator(
      [what](std::string& s) -> std::string {
        std::error_code ec;
        const std::filesystem::path p(s);
        if (std::filesystem::is_directory(p, ec)) return s + ": is a folder, not a " + what;
        if (!std::filesystem::exists(p, ec)) return s + ": " + what + " not found";
        return {};
      },
      "");
}

/// An existing folder; the error is "<path>: <what> not found" (or "is not a folder").
inline CLI::Validator existing_folder(std::string what = "folder") {
  return CLI::Validator(
      [what](std::string& s) -> std::string {
        std::error_code ec;
        const std::filesystem::path p(s);
        if (!std::filesystem::exists(p, ec)) return s + ": " + what + " not found";
        if (!std::filesystem::is_directory(p, ec)) return s + ": is not a folder";
        return {};
      },
      "");
}

/// An existing file or folder; the error is "<path>: not found".
inline CLI::Validator existing_path() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::error_code ec;
        return std::filesystem::exists(std::filesystem::path(s), ec) ? std::string() : s + ": not found";
      },
      "PATH");
}

// ----------------------------------------------------------------- the shared vocabulary
// One name, one meaning, one unit in every program (README.md, "Options").

/// The names of the scene-flow presets, "{fast,realtime,balanced,accurate}".
inline std::string flow_preset_names() {
  namespace kf = flow;
  return names_of({kf::preset::fast, kf::preset::realtime, kf::preset::balanced, kf::preset::accurate},
                  [](kf::preset p) { return kf::to_string(p); });
}

/// --flow-preset NAME: the scene-flow solver's preset (flow::preset_from_string).
inline CLI::Option* add_flow_preset(CLI::App& app, std::string& name) {
  return app.add_option("--flow-preset", name, "Scene-flow speed/accuracy preset (docs/scene_flow.md)")
      ->check(parsed_by(flow::preset_from_string, flow_preset_names()));
}

/// --track-stride PX: the tracker's sampling grid, pixels (>= 1).
inline CLI::Option* add_track_stride(CLI::App& app, int& px) {
  return app.add_option("--track-stride", px, "Tracker sampling grid, pixels between new tracks")->check(integer(1, 1000000));
}

/// --track-length FRAMES: the tracks' length, frames (0 = as long as they last).
inline CLI::Option* add_track_length(CLI::App& app, int& frames) {
  return app.add_option("--track-length", frames, "Track length, frames (0: as long as they last)")->check(integer(0, 1000000));
}

/// --min-spread METRES: the tracker's static test, a track moving less is dropped.
inline CLI::Option* add_min_spread(CLI::App& app, double& metres) {
  return app.add_option("--min-spread", metres, "Static-track threshold: tracks spreading less are dropped, metres")
      ->check(non_negative());
}

namespace detail {

/// argv with the old spellings of `aliases` replaced (`--old v` and `--old=v`), a one-line
/// warning per old spelling used, in CLI11's reversed order.
inline std::vector<std::string> rewrite_aliases(const std::string& program, int argc, char** argv,
                                                const std::vector<alias>& aliases) {
  std::vector<std::string> args;
  std::vector<std::string> warned;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    for (const auto& [old_name, new_name] : aliases) {
      const bool exact = a == old_name;
      if (!exact && a.rfind(old_name + "=", 0) != 0) continue;
      if (std::find(warned.begin(), warned.end(), old_name) == warned.end()) {
        std::fprintf(stderr, "%s: warning: %s is deprecated, use %s\n", program.c_str(), old_name.c_str(), new_name.c_str());
        warned.push_back(old_name);
      }
      a = new_name + a.substr(old_name.size());
      break;
    }
    args.push_back(std::move(a));
  }
  return {args.rbegin(), args.rend()};
}

/// Every option name of `app` and its subcommands ("--out", "-h", ...).
inline void option_names(const CLI::App& app, std::vector<std::string>& out) {
  for (const CLI::Option* o : app.get_options()) {
    for (const auto& n : o->get_lnames()) out.push_back("--" + n);
    for (const auto& n : o->get_snames()) out.push_back("-" + n);
  }
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) option_names(*sub, out);
}

/// The first word of `args` (reversed) that looks like an option but names none: CLI11 would
/// report it only after the values' validators, and then as a stray value.  Negative numbers
/// ("-1,450,224,187") and "-" are values.
inline std::string unknown_option(const CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> names;
  option_names(app, names);
  for (auto it = args.rbegin(); it != args.rend(); ++it) {
    const std::string& a = *it;
    if (a == "--") break;
    if (a.size() < 2 || a[0] != '-' || std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.') continue;
    const std::string name = a.substr(0, a.find('='));
    if (std::find(names.begin(), names.end(), name) == names.end()) return name;
  }
  return {};
}

/// One line for a CLI11 parse error: unknown options are named as such.
inline std::string describe(const CLI::ParseError& e, const std::vector<std::string>& args) {
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
    // args are reversed: the first unexpected word in command-line order is the last match.
    for (auto it = args.rbegin(); it != args.rend(); ++it) {
      const std::string msg = e.what();
      const std::string& a = *it;
      if (a.size() > 1 && a[0] == '-' && msg.find(a.substr(0, a.find('='))) != std::string::npos)
        return "unknown option '" + a.substr(0, a.find('=')) + "' (see --help)";
    }
    for (auto it = args.rbegin(); it != args.rend(); ++it)
      if (std::string(e.what()).find(*it) != std::string::npos) return "unexpected argument '" + *it + "' (see --help)";
  }
  return e.what();
}

}  // namespace detail

/// Parses argv into `app` (after the aliases), then runs `body`; returns the exit status:
/// 0 for help and version, 2 for a usage error (parse errors, `usage_error` from `body`),
/// 1 for any other exception from `body`, else what `body` returns.  Every diagnostic is
/// one line on stderr, "<program>: ...".
inline int run(CLI::App& app, int argc, char** argv, const std::vector<alias>& aliases, const std::function<int()>& body) {
  const std::string program = app.get_name();
  std::vector<std::string> args = detail::rewrite_aliases(program, argc, argv, aliases);
  const std::vector<std::string> words = args;
  if (const std::string u = detail::unknown_option(app, words); !u.empty()) {
    std::fprintf(stderr, "%s: unknown option '%s' (see --help)\n", program.c_str(), u.c_str());
    return 2;
  }
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version: stdout, 0
    std::fprintf(stderr, "%s: %s\n", program.c_str(), detail::describe(e, words).c_str());
    return 2;
  }
  try {
    return body();
  } catch (const usage_error& e) {
    std::fprintf(stderr, "%s: %s\n", program.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program.c_str(), e.what());
    return 1;
  }
}

/// The data folder a program reads when none is given: KINTRAJ_DATA_DIR from the
/// environment (never a path fixed at build time); empty when unset.
inline std::filesystem::path data_dir_from_environment() {
  const char* d = std::getenv("KINTRAJ_DATA_DIR");
  return d && *d ? std::filesystem::path(d) : std::filesystem::path();
}

}  // namespace kintraj::cli

#endif  // KINTRAJ_EXAMPLES_COMMON_CLI_HPP
