// The only translation unit that includes spdlog (core/logging.hpp says why).
// spdlog holds the loggers, their levels and the sink; the line itself is
// ours (LineFormatter), because the JSON format carries fields spdlog's
// pattern language cannot: the mission and the vehicle of the line.
#include "bondline/core/logging.hpp"

#include <spdlog/logger.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>

namespace bondline::logging {
namespace {

constexpr std::array<Component, 9> kComponents{Component::sim,          Component::agents, Component::behaviors,
                                               Component::orchestrator, Component::bus,    Component::api,
                                               Component::runner,       Component::service, Component::cli};
constexpr std::array<Level, 6> kLevels{Level::trace, Level::debug, Level::info, Level::warn, Level::error, Level::off};

spdlog::level::level_enum toSpdlog(Level level) {
  switch (level) {
    case Level::trace: return spdlog::level::trace;
    case Level::debug: return spdlog::level::debug;
    case Level::info: return spdlog::level::info;
    case Level::warn: return spdlog::level::warn;
    case Level::error: return spdlog::level::err;
    case Level::off: return spdlog::level::off;
  }
  return spdlog::level::off;
}

Level fromSpdlog(spdlog::level::level_enum level) {
  switch (level) {
    case spdlog::level::trace: return Level::trace;
    case spdlog::level::debug: return Level::debug;
    case spdlog::level::info: return Level::info;
    case spdlog::level::warn: return Level::warn;
    case spdlog::level::err:
    case spdlog::level::critical: return Level::error;
    default: return Level::off;
  }
}

// The context of the line being written. spdlog's loggers here are
// synchronous: the formatter runs on the thread that logs, inside log().
thread_local const Context* t_context = nullptr;

std::string isoTime(long long unix_time_ns) {
  const long long seconds = unix_time_ns >= 0 ? unix_time_ns / 1'000'000'000 : (unix_time_ns + 1) / 1'000'000'000 - 1;
  const long long milliseconds = (unix_time_ns - seconds * 1'000'000'000) / 1'000'000;
  const std::time_t whole = static_cast<std::time_t>(seconds);
  std::tm utc{};
  gmtime_r(&whole, &utc);
  char text[40];
  const std::size_t length = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(text + length, sizeof text - length, ".%03lldZ", milliseconds);
  return text;
}

class LineFormatter final : public spdlog::formatter {
 public:
  explicit LineFormatter(Format format) : format_(format) {}

  void format(const spdlog::details::log_msg& message, spdlog::memory_buf_t& destination) override {
    const long long time_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(message.time.time_since_epoch()).count();
    const Context context = t_context ? *t_context : Context{};
    const std::string_view component(message.logger_name.data(), message.logger_name.size());
    const std::string_view payload(message.payload.data(), message.payload.size());
    const Level level = fromSpdlog(message.level);
    std::string line = format_ == Format::json ? jsonLine(time_ns, level, component, context, payload)
                                               : textLine(time_ns, level, component, context, payload);
    line.push_back('\n');
    destination.append(line.data(), line.data() + line.size());
  }

  std::unique_ptr<spdlog::formatter> clone() const override { return std::make_unique<LineFormatter>(format_); }

 private:
  Format format_;
};

spdlog::sink_ptr makeSink(const Settings& settings) {
  spdlog::sink_ptr sink;
  if (settings.file.empty()) {
    sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  } else {
    sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(settings.file, false);
  }
  sink->set_formatter(std::make_unique<LineFormatter>(settings.format));
  return sink;
}

struct Loggers {
  Loggers() {
    const spdlog::sink_ptr sink = makeSink(Settings{});
    for (std::size_t i = 0; i < kComponents.size(); ++i) {
      loggers[i] = std::make_shared<spdlog::logger>(componentName(kComponents[i]), sink);
      loggers[i]->set_level(toSpdlog(Settings{}.level));
      // Every line reaches the file at once: a crash loses none.
      loggers[i]->flush_on(spdlog::level::trace);
    }
  }
  std::array<std::shared_ptr<spdlog::logger>, kComponents.size()> loggers;
};

Loggers& loggers() {
  static Loggers instance;
  return instance;
}

spdlog::logger& loggerOf(Component component) { return *loggers().loggers[static_cast<std::size_t>(component)]; }

template <class Values, class NameOf>
std::string joinedNames(const Values& values, NameOf name_of) {
  std::string names;
  for (const auto value : values) names += std::string(names.empty() ? "" : ", ") + name_of(value);
  return names;
}

}  // namespace

const char* levelName(Level level) {
  switch (level) {
    case Level::trace: return "trace";
    case Level::debug: return "debug";
    case Level::info: return "info";
    case Level::warn: return "warn";
    case Level::error: return "error";
    case Level::off: return "off";
  }
  return "off";
}

const char* formatName(Format format) { return format == Format::json ? "json" : "text"; }

const char* componentName(Component component) {
  switch (component) {
    case Component::sim: return "sim";
    case Component::agents: return "agents";
    case Component::behaviors: return "behaviors";
    case Component::orchestrator: return "orchestrator";
    case Component::bus: return "bus";
    case Component::api: return "api";
    case Component::runner: return "runner";
    case Component::service: return "service";
    case Component::cli: return "cli";
  }
  return "unknown";
}

std::optional<Level> levelFromName(std::string_view name) {
  for (const Level level : kLevels) {
    if (name == levelName(level)) return level;
  }
  return std::nullopt;
}

std::optional<Format> formatFromName(std::string_view name) {
  for (const Format format : {Format::text, Format::json}) {
    if (name == formatName(format)) return format;
  }
  return std::nullopt;
}

std::string levelNames() { return joinedNames(kLevels, levelName); }
std::string formatNames() { return joinedNames(std::array{Format::text, Format::json}, formatName); }

Status<LoggingCode> configure(const Settings& settings) {
  // spdlog would create missing directories; a mistyped path is refused instead.
  if (!settings.file.empty()) {
    const std::filesystem::path parent = std::filesystem::path(settings.file).parent_path();
    std::error_code ignored;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ignored)) {
      return failure(LoggingCode::cannot_open,
                     "cannot open '" + settings.file + "' for appending: " + parent.string() + " is not a directory");
    }
  }
  spdlog::sink_ptr sink;
  try {
    sink = makeSink(settings);
  } catch (const spdlog::spdlog_ex& error) {
    return failure(LoggingCode::cannot_open, "cannot open '" + settings.file + "' for appending: " + error.what());
  }
  for (const auto& logger : loggers().loggers) {
    logger->flush();
    logger->sinks().assign(1, sink);
    logger->set_level(toSpdlog(settings.level));
  }
  return {};
}

void flush() {
  for (const auto& logger : loggers().loggers) logger->flush();
}

bool Logger::enabled(Level level) const { return level != Level::off && loggerOf(component_).should_log(toSpdlog(level)); }

void Logger::log(Level level, std::string_view message, const Context& context) const {
  if (!enabled(level)) return;
  t_context = &context;
  loggerOf(component_).log(toSpdlog(level), spdlog::string_view_t(message.data(), message.size()));
  t_context = nullptr;
}

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string jsonLine(long long unix_time_ns, Level level, std::string_view component, const Context& context,
                     std::string_view message) {
  nlohmann::ordered_json line;
  line["time"] = isoTime(unix_time_ns);
  line["level"] = levelName(level);
  line["component"] = std::string(component);
  if (!context.mission.empty()) line["mission"] = std::string(context.mission);
  if (!context.vehicle.empty()) line["vehicle"] = std::string(context.vehicle);
  line["message"] = std::string(message);
  // Not valid UTF-8 (a path, a peer's bytes): replaced, never a broken line.
  return line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string textLine(long long unix_time_ns, Level level, std::string_view component, const Context& context,
                     std::string_view message) {
  std::string line = isoTime(unix_time_ns);
  line += ' ';
  line += levelName(level);
  line.append(6 - std::string_view(levelName(level)).size(), ' ');
  line.append(component);
  line += ": ";
  line.append(message);
  if (!context.mission.empty() || !context.vehicle.empty()) {
    line += " (";
    if (!context.mission.empty()) line.append("mission ").append(context.mission);
    if (!context.mission.empty() && !context.vehicle.empty()) line += ", ";
    if (!context.vehicle.empty()) line.append("vehicle ").append(context.vehicle);
    line += ')';
  }
  return line;
}

}  // namespace bondline::logging
