#include "bondline/api/metrics_registry.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>

namespace bondline::api {
namespace {

bool isMetricName(const std::string& name, bool colon_allowed) {
  if (name.empty()) return false;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || (colon_allowed && c == ':');
    const bool digit = c >= '0' && c <= '9';
    if (!(letter || (i > 0 && digit))) return false;
  }
  return true;
}

}  // namespace

std::string formatSampleValue(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  char text[32];
  const auto [end, error] = std::to_chars(text, text + sizeof text, value);
  if (error != std::errc()) return "NaN";
  return std::string(text, end);
}

std::string escapeLabelValue(const std::string& value) {
  std::string escaped;
  escaped.reserve(value.size());
  for (const char c : value) {
    if (c == '\\') escaped += "\\\\";
    else if (c == '"') escaped += "\\\"";
    else if (c == '\n') escaped += "\\n";
    else escaped += c;
  }
  return escaped;
}

std::string escapeHelp(const std::string& help) {
  std::string escaped;
  escaped.reserve(help.size());
  for (const char c : help) {
    if (c == '\\') escaped += "\\\\";
    else if (c == '\n') escaped += "\\n";
    else escaped += c;
  }
  return escaped;
}

MetricFamily::MetricFamily(std::string name, std::string help, std::vector<std::string> label_names)
    : name_(std::move(name)), help_(std::move(help)), label_names_(std::move(label_names)) {
  if (!isMetricName(name_, true)) throw std::logic_error("metric name '" + name_ + "' is not valid");
  std::set<std::string> seen;
  for (const std::string& label : label_names_) {
    if (!isMetricName(label, false) || label.rfind("__", 0) == 0) {
      throw std::logic_error("metric " + name_ + ": label name '" + label + "' is not valid");
    }
    if (!seen.insert(label).second) throw std::logic_error("metric " + name_ + ": label '" + label + "' given twice");
  }
}

void MetricFamily::checkLabels(const LabelValues& values) const {
  if (values.size() != label_names_.size()) {
    throw std::logic_error("metric " + name_ + ": " + std::to_string(values.size()) + " label values for " +
                           std::to_string(label_names_.size()) + " labels");
  }
}

std::string MetricFamily::labelText(const LabelValues& values, const std::string& extra) const {
  if (values.empty() && extra.empty()) return {};
  std::string text = "{";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += ',';
    text += label_names_[i] + "=\"" + escapeLabelValue(values[i]) + "\"";
  }
  if (!extra.empty()) text += (values.empty() ? "" : ",") + extra;
  return text + "}";
}

void MetricFamily::renderHeader(std::string& out, const char* type) const {
  out += "# HELP " + name_ + " " + escapeHelp(help_) + "\n";
  out += "# TYPE " + name_ + " " + type + "\n";
}

void CounterFamily::increment(const LabelValues& values, double amount) {
  checkLabels(values);
  if (!(amount >= 0.0)) throw std::logic_error("counter " + name_ + ": an increment must be >= 0");
  std::lock_guard lock(mutex_);
  series_[values] += amount;
}

double CounterFamily::value(const LabelValues& values) const {
  std::lock_guard lock(mutex_);
  const auto found = series_.find(values);
  return found == series_.end() ? 0.0 : found->second;
}

void CounterFamily::render(std::string& out) const {
  renderHeader(out, "counter");
  std::lock_guard lock(mutex_);
  for (const auto& [labels, value] : series_) out += name_ + labelText(labels) + " " + formatSampleValue(value) + "\n";
}

void GaugeFamily::set(const LabelValues& values, double value) {
  checkLabels(values);
  std::lock_guard lock(mutex_);
  series_[values] = value;
}

void GaugeFamily::clear() {
  std::lock_guard lock(mutex_);
  series_.clear();
}

double GaugeFamily::value(const LabelValues& values) const {
  std::lock_guard lock(mutex_);
  const auto found = series_.find(values);
  return found == series_.end() ? 0.0 : found->second;
}

void GaugeFamily::render(std::string& out) const {
  renderHeader(out, "gauge");
  std::lock_guard lock(mutex_);
  for (const auto& [labels, value] : series_) out += name_ + labelText(labels) + " " + formatSampleValue(value) + "\n";
}

HistogramFamily::HistogramFamily(std::string name, std::string help, std::vector<std::string> label_names,
                                 std::vector<double> bounds)
    : MetricFamily(std::move(name), std::move(help), std::move(label_names)), bounds_(std::move(bounds)) {
  if (std::find(label_names_.begin(), label_names_.end(), "le") != label_names_.end()) {
    throw std::logic_error("histogram " + name_ + ": 'le' is the bucket label");
  }
  if (bounds_.empty()) throw std::logic_error("histogram " + name_ + ": needs at least one bucket");
  for (std::size_t i = 0; i < bounds_.size(); ++i) {
    if (!std::isfinite(bounds_[i]) || (i > 0 && bounds_[i] <= bounds_[i - 1])) {
      throw std::logic_error("histogram " + name_ + ": bucket bounds must be finite and strictly increasing");
    }
  }
}

void HistogramFamily::observe(const LabelValues& values, double value) {
  checkLabels(values);
  if (std::isnan(value)) return;  // not a measurement: counting it would poison the sum
  const auto bucket = static_cast<std::size_t>(std::lower_bound(bounds_.begin(), bounds_.end(), value) - bounds_.begin());
  std::lock_guard lock(mutex_);
  Series& series = series_[values];
  if (series.bucket_counts.empty()) series.bucket_counts.assign(bounds_.size() + 1, 0);
  ++series.bucket_counts[bucket];
  series.sum += value;
  ++series.count;
}

std::uint64_t HistogramFamily::count(const LabelValues& values) const {
  std::lock_guard lock(mutex_);
  const auto found = series_.find(values);
  return found == series_.end() ? 0 : found->second.count;
}

void HistogramFamily::render(std::string& out) const {
  renderHeader(out, "histogram");
  std::lock_guard lock(mutex_);
  for (const auto& [labels, series] : series_) {
    std::uint64_t cumulative = 0;
    for (std::size_t i = 0; i <= bounds_.size(); ++i) {
      cumulative += series.bucket_counts[i];
      const std::string bound = i < bounds_.size() ? formatSampleValue(bounds_[i]) : "+Inf";
      out += name_ + "_bucket" + labelText(labels, "le=\"" + bound + "\"") + " " + std::to_string(cumulative) + "\n";
    }
    out += name_ + "_sum" + labelText(labels) + " " + formatSampleValue(series.sum) + "\n";
    out += name_ + "_count" + labelText(labels) + " " + std::to_string(series.count) + "\n";
  }
}

template <class Family, class... Arguments>
Family& MetricsRegistry::add(const std::string& name, Arguments&&... arguments) {
  auto family = std::make_unique<Family>(name, std::forward<Arguments>(arguments)...);
  Family& added = *family;
  std::lock_guard lock(mutex_);
  for (const auto& existing : families_) {
    if (existing->name() == name) throw std::logic_error("metric " + name + " registered twice");
  }
  families_.push_back(std::move(family));
  return added;
}

CounterFamily& MetricsRegistry::counter(const std::string& name, const std::string& help,
                                        std::vector<std::string> label_names) {
  return add<CounterFamily>(name, help, std::move(label_names));
}

GaugeFamily& MetricsRegistry::gauge(const std::string& name, const std::string& help,
                                    std::vector<std::string> label_names) {
  return add<GaugeFamily>(name, help, std::move(label_names));
}

HistogramFamily& MetricsRegistry::histogram(const std::string& name, const std::string& help,
                                            std::vector<std::string> label_names, std::vector<double> bounds) {
  return add<HistogramFamily>(name, help, std::move(label_names), std::move(bounds));
}

void MetricsRegistry::addCollector(std::function<void()> collector) {
  std::lock_guard lock(mutex_);
  collectors_.push_back(std::move(collector));
}

std::string MetricsRegistry::render() const {
  // One scrape at a time: collectors clear and refill their gauges.
  std::lock_guard lock(mutex_);
  for (const auto& collector : collectors_) collector();
  std::string out;
  for (const auto& family : families_) family->render(out);
  return out;
}

}  // namespace bondline::api
