// The command-line parser every `didslam` subcommand shares: each command
// declares its options (a switch, or an option with one value, and what to do
// with it) and parse() walks argv once, so "unknown option", "missing value"
// and --help behave alike in every command.
//
// Messages: "<command>: <reason> (<hint>)" on stderr, where the reason of a
// bad or missing value is the option's own sentence ("--fps takes a number
// from 0.1 to 1000"), so it also says what a good value is.
#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace didslam::tool {

class OptionParser {
 public:
  enum class Parsed { kOk, kHelp, kBad };

  /// command: "didslam run"; hint: "try --help"; help prints --help's text.
  OptionParser(const char* command, const char* hint, void (*help)(std::FILE*))
      : command_(command), hint_(hint), help_(help) {}

  /// A switch without a value.
  void flag(const char* name, std::function<void()> on);
  /// An option that takes the next argument, whatever it is. on() false (a
  /// bad value), or no next argument, is the error `reason`.
  void value(const char* name, const char* reason, std::function<bool(const char*)> on);
  /// As value(), but the message quotes the value given: "<reason> '<value>'".
  void quotedValue(const char* name, const char* reason, std::function<bool(const char*)> on);
  /// Arguments that are not options ("-" is one); without this, any is an
  /// unknown option. on() false is the error `reason`.
  void positional(const char* reason, std::function<bool(const char*)> on);

  /// --help / -h prints the help on stdout (kHelp); a bad argument prints
  /// one message (kBad).
  Parsed parse(int argc, char** argv) const;

  /// Prints "<command>: <reason>[ '<value>'] (<hint>)"; returns 2, the exit
  /// status of bad usage.
  int usageError(const std::string& reason, const char* value = nullptr) const;

 private:
  struct Option {
    const char* name;
    const char* reason;
    bool takes_value;
    bool quote_value;
    std::function<bool(const char*)> on;
  };
  const Option* find(const char* name) const;

  const char* command_;
  const char* hint_;
  void (*help_)(std::FILE*);
  std::vector<Option> options_;
  Option positional_{nullptr, nullptr, false, false, nullptr};
};

/// Prints "<command>: <reason>[ '<value>'] (<hint>)" on stderr; returns 2,
/// the exit status of bad usage (commands.hpp).
int usageError(const char* command, const char* hint, const std::string& reason,
               const char* value = nullptr);

/// The exit status a command returns when parse() did not give kOk: 0 after
/// --help, 2 after bad usage.
inline int exitStatusOf(OptionParser::Parsed parsed) {
  return parsed == OptionParser::Parsed::kHelp ? 0 : 2;
}

}  // namespace didslam::tool
