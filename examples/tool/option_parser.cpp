#include "option_parser.hpp"

#include <cstring>

namespace didslam::tool {

void OptionParser::flag(const char* name, std::function<void()> on) {
  options_.push_back(Option{name, nullptr, false, false, [on](const char*) {
                              on();
                              return true;
                            }});
}

void OptionParser::value(const char* name, const char* reason, std::function<bool(const char*)> on) {
  options_.push_back(Option{name, reason, true, false, std::move(on)});
}

void OptionParser::quotedValue(const char* name, const char* reason,
                               std::function<bool(const char*)> on) {
  options_.push_back(Option{name, reason, true, true, std::move(on)});
}

void OptionParser::positional(const char* reason, std::function<bool(const char*)> on) {
  positional_ = Option{nullptr, reason, false, false, std::move(on)};
}

const OptionParser::Option* OptionParser::find(const char* name) const {
  for (const Option& o : options_)
    if (std::strcmp(o.name, name) == 0) return &o;
  return nullptr;
}

OptionParser::Parsed OptionParser::parse(int argc, char** argv) const {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      help_(stdout);
      return Parsed::kHelp;
    }
    const bool is_option = a[0] == '-' && a[1] != '\0';
    if (!is_option && positional_.on) {
      if (positional_.on(a)) continue;
      usageError(positional_.reason);
      return Parsed::kBad;
    }
    const Option* o = is_option ? find(a) : nullptr;
    if (o == nullptr) {
      usageError("unknown option", a);
      return Parsed::kBad;
    }
    // A missing value is the option's own error, as a bad one.
    const char* v = o->takes_value && i + 1 < argc ? argv[++i] : nullptr;
    if ((o->takes_value && v == nullptr) || !o->on(v)) {
      usageError(o->reason, o->quote_value ? (v ? v : "") : nullptr);
      return Parsed::kBad;
    }
  }
  return Parsed::kOk;
}

int OptionParser::usageError(const std::string& reason, const char* value) const {
  return tool::usageError(command_, hint_, reason, value);
}

int usageError(const char* command, const char* hint, const std::string& reason, const char* value) {
  if (value != nullptr)
    std::fprintf(stderr, "%s: %s '%s' (%s)\n", command, reason.c_str(), value, hint);
  else
    std::fprintf(stderr, "%s: %s (%s)\n", command, reason.c_str(), hint);
  return 2;
}

}  // namespace didslam::tool
