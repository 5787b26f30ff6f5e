#pragma once
// The one logging path of every library: a named logger per component, with
// levels, written as text or as one JSON object per line. spdlog does the
// work behind this header (core/src/logging.cpp is the only file that
// includes it: its headers cost seconds per translation unit).
//
// Log lines are for diagnosis. What a command prints for people (summaries,
// progress, `bondline serve: listening on ...`, its errors for bad input)
// is not logging and keeps its own place on stdout or stderr.
//
// The default level is warn, so a command shows what it showed before unless
// asked for more; the commands set it from --log-level, --log-format and
// --log-file (apps/bondline). Thread-safe: configure once at start, then log
// from any thread.
#include <optional>
#include <string>
#include <string_view>

#include "bondline/core/result.hpp"

namespace bondline::logging {

enum class Level { trace, debug, info, warn, error, off };
enum class Format { text, json };
enum class Component { sim, agents, behaviors, orchestrator, bus, api, runner, service, cli };

const char* levelName(Level level);
const char* formatName(Format format);
const char* componentName(Component component);
std::optional<Level> levelFromName(std::string_view name);
std::optional<Format> formatFromName(std::string_view name);
// "trace, debug, info, warn, error, off": for messages naming the choices.
std::string levelNames();
std::string formatNames();

struct Settings {
  Level level = Level::warn;
  Format format = Format::text;
  std::string file;  // empty: stderr; otherwise appended to
};

enum class LoggingCode { ok, cannot_open };

// Applies to every component's logger. Fails, changing nothing, when the file
// cannot be opened for appending.
[[nodiscard]] Status<LoggingCode> configure(const Settings& settings);
// Writes out what the sink buffers (a file sink); called before exit.
void flush();

// What a line is about, when the caller knows it: shown as fields of its own
// ("mission", "vehicle" in JSON) rather than inside the message.
struct Context {
  std::string_view mission;
  std::string_view vehicle;
};

// One component's logger; cheap to copy, valid for the whole program.
class Logger {
 public:
  explicit Logger(Component component) : component_(component) {}

  // Whether a line of this level would be written: check it before building
  // an expensive message on a hot path.
  bool enabled(Level level) const;
  void log(Level level, std::string_view message, const Context& context = {}) const;

  void trace(std::string_view message, const Context& context = {}) const { log(Level::trace, message, context); }
  void debug(std::string_view message, const Context& context = {}) const { log(Level::debug, message, context); }
  void info(std::string_view message, const Context& context = {}) const { log(Level::info, message, context); }
  void warn(std::string_view message, const Context& context = {}) const { log(Level::warn, message, context); }
  void error(std::string_view message, const Context& context = {}) const { log(Level::error, message, context); }

  Component component() const { return component_; }

 private:
  Component component_;
};

inline Logger logger(Component component) { return Logger(component); }

// A number for a message, with `decimals` places: "61.20" (std::to_string
// gives six, whatever the quantity).
std::string fixed(double value, int decimals = 2);

// One line as the JSON format writes it (without the newline): time as
// ISO-8601 UTC with milliseconds, level, component, mission and vehicle when
// given, message; every string escaped as JSON requires (invalid UTF-8 is
// replaced by U+FFFD). `unix_time_ns` is the wall time of the line. Public
// for the tests; the sink uses it.
std::string jsonLine(long long unix_time_ns, Level level, std::string_view component, const Context& context,
                     std::string_view message);
// The text format's line: "2026-12-25T05:30:00.123Z warn  bus: message (mission m-1, vehicle sprayer)".
std::string textLine(long long unix_time_ns, Level level, std::string_view component, const Context& context,
                     std::string_view message);

}  // namespace bondline::logging
