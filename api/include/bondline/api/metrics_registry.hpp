#pragma once
// A small Prometheus metrics registry: counters, gauges and histograms with
// labels, rendered in the text exposition format 0.0.4 for GET /metrics.
// Ours rather than a client library: the project takes no new C++
// dependency for ~300 lines, and the format is small and fixed.
//
// A family has a name, a help text and label names; its series are keyed by
// label values (in the order of the label names). Families render in the
// order they were registered, series sorted by their label values. Collectors
// (addCollector) run at the start of every render: they set the gauges that
// are read from elsewhere at scrape time (missions by state, the fleet).
//
// Thread-safe: families take their own mutex; render() takes the registry's.
// Names that break the format (a metric or label name outside
// [a-zA-Z_:][a-zA-Z0-9_:]*, a label "le" on a histogram, a label name given
// twice) and label values of the wrong count are programming errors:
// std::logic_error.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace bondline::api {

using LabelValues = std::vector<std::string>;

inline constexpr const char* kMetricsContentType = "text/plain; version=0.0.4; charset=utf-8";

class MetricFamily {
 public:
  MetricFamily(std::string name, std::string help, std::vector<std::string> label_names);
  virtual ~MetricFamily() = default;
  MetricFamily(const MetricFamily&) = delete;
  MetricFamily& operator=(const MetricFamily&) = delete;

  const std::string& name() const { return name_; }
  virtual void render(std::string& out) const = 0;

 protected:
  void checkLabels(const LabelValues& values) const;
  // {a="x",b="y"} with `extra` (e.g. le="0.5") appended; empty without labels.
  std::string labelText(const LabelValues& values, const std::string& extra = {}) const;
  void renderHeader(std::string& out, const char* type) const;

  std::string name_;
  std::string help_;
  std::vector<std::string> label_names_;
  mutable std::mutex mutex_;
};

class CounterFamily final : public MetricFamily {
 public:
  using MetricFamily::MetricFamily;
  // `amount` must be >= 0 (a counter only goes up): std::logic_error otherwise.
  void increment(const LabelValues& values, double amount = 1.0);
  double value(const LabelValues& values) const;
  void render(std::string& out) const override;

 private:
  std::map<LabelValues, double> series_;
};

class GaugeFamily final : public MetricFamily {
 public:
  using MetricFamily::MetricFamily;
  void set(const LabelValues& values, double value);
  // Drops every series: a collector that rebuilds the family from what exists
  // now (a vehicle gone) clears it first.
  void clear();
  double value(const LabelValues& values) const;
  void render(std::string& out) const override;

 private:
  std::map<LabelValues, double> series_;
};

class HistogramFamily final : public MetricFamily {
 public:
  // `bounds`: the upper bounds of the buckets, strictly increasing and finite
  // (+Inf is always added).
  HistogramFamily(std::string name, std::string help, std::vector<std::string> label_names,
                  std::vector<double> bounds);
  void observe(const LabelValues& values, double value);
  std::uint64_t count(const LabelValues& values) const;
  void render(std::string& out) const override;

 private:
  struct Series {
    std::vector<std::uint64_t> bucket_counts;  // per bucket, not cumulative; the last is +Inf
    double sum = 0.0;
    std::uint64_t count = 0;
  };
  std::vector<double> bounds_;
  std::map<LabelValues, Series> series_;
};

class MetricsRegistry {
 public:
  // The family lives as long as the registry. A name registered twice is a
  // std::logic_error.
  CounterFamily& counter(const std::string& name, const std::string& help, std::vector<std::string> label_names = {});
  GaugeFamily& gauge(const std::string& name, const std::string& help, std::vector<std::string> label_names = {});
  HistogramFamily& histogram(const std::string& name, const std::string& help, std::vector<std::string> label_names,
                             std::vector<double> bounds);
  void addCollector(std::function<void()> collector);

  // The whole page in the text format 0.0.4 (runs the collectors first).
  std::string render() const;

 private:
  template <class Family, class... Arguments>
  Family& add(const std::string& name, Arguments&&... arguments);

  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<MetricFamily>> families_;
  std::vector<std::function<void()>> collectors_;
};

// A sample value as the format writes it: shortest round-trip decimal,
// "+Inf", "-Inf", "NaN".
std::string formatSampleValue(double value);
// A label value escaped for the format: backslash, double quote, line feed.
std::string escapeLabelValue(const std::string& value);
// A HELP text escaped for the format: backslash, line feed.
std::string escapeHelp(const std::string& help);

}  // namespace bondline::api
