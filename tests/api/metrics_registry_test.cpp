// The metrics registry's page, byte for byte where the format fixes it, and
// read back by the reference parser (prometheus_client) where escaping and
// histogram shape matter; the router's /metrics route and request hook.
#include "bondline/api/metrics_registry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bondline/api/router.hpp"
#include "support/api_test_support.hpp"
#include "support/fake_mission_service.hpp"
#include "support/metrics_parser.hpp"

namespace bondline::api {
namespace {

using nlohmann::json;
using testing::parseMetricsPage;

TEST(MetricsRegistryTest, CounterAndGaugeRenderHelpTypeAndSortedSeries) {
  MetricsRegistry registry;
  CounterFamily& requests = registry.counter("demo_requests_total", "Requests", {"route", "status"});
  GaugeFamily& temperature = registry.gauge("demo_temperature_celsius", "Temperature");
  requests.increment({"/b", "200"});
  requests.increment({"/a", "404"}, 2.0);
  requests.increment({"/b", "200"});
  temperature.set({}, -3.25);
  EXPECT_EQ(registry.render(),
            "# HELP demo_requests_total Requests\n"
            "# TYPE demo_requests_total counter\n"
            "demo_requests_total{route=\"/a\",status=\"404\"} 2\n"
            "demo_requests_total{route=\"/b\",status=\"200\"} 2\n"
            "# HELP demo_temperature_celsius Temperature\n"
            "# TYPE demo_temperature_celsius gauge\n"
            "demo_temperature_celsius -3.25\n");
  EXPECT_EQ(requests.value({"/b", "200"}), 2.0);
  temperature.clear();
  EXPECT_EQ(registry.render().find("demo_temperature_celsius -3.25"), std::string::npos);
}

TEST(MetricsRegistryTest, HistogramBucketsAreCumulativeWithInfSumAndCount) {
  MetricsRegistry registry;
  HistogramFamily& latency = registry.histogram("demo_latency_seconds", "Latency", {"route"}, {0.1, 0.5, 1.0});
  for (const double value : {0.05, 0.1, 0.3, 0.7, 2.0}) latency.observe({"/x"}, value);
  latency.observe({"/x"}, std::nan(""));  // not a measurement: not counted
  EXPECT_EQ(registry.render(),
            "# HELP demo_latency_seconds Latency\n"
            "# TYPE demo_latency_seconds histogram\n"
            "demo_latency_seconds_bucket{route=\"/x\",le=\"0.1\"} 2\n"
            "demo_latency_seconds_bucket{route=\"/x\",le=\"0.5\"} 3\n"
            "demo_latency_seconds_bucket{route=\"/x\",le=\"1\"} 4\n"
            "demo_latency_seconds_bucket{route=\"/x\",le=\"+Inf\"} 5\n"
            "demo_latency_seconds_sum{route=\"/x\"} 3.15\n"
            "demo_latency_seconds_count{route=\"/x\"} 5\n");
  EXPECT_EQ(latency.count({"/x"}), 5u);
}

TEST(MetricsRegistryTest, EscapingAndSpecialValuesFollowTheFormat) {
  EXPECT_EQ(escapeLabelValue("a\\b\"c\nd"), "a\\\\b\\\"c\\nd");
  EXPECT_EQ(escapeHelp("line one\nback\\slash \"quoted\""), "line one\\nback\\\\slash \"quoted\"");
  EXPECT_EQ(formatSampleValue(std::numeric_limits<double>::infinity()), "+Inf");
  EXPECT_EQ(formatSampleValue(-std::numeric_limits<double>::infinity()), "-Inf");
  EXPECT_EQ(formatSampleValue(std::nan("")), "NaN");
  EXPECT_EQ(formatSampleValue(0.1), "0.1");
  EXPECT_EQ(formatSampleValue(1e-7), "1e-07");
  EXPECT_EQ(formatSampleValue(12345678901234.0), "12345678901234");
}

TEST(MetricsRegistryTest, NamesThatWouldBreakThePageAreProgrammingErrors) {
  MetricsRegistry registry;
  EXPECT_THROW(registry.gauge("9lives", "x"), std::logic_error);
  EXPECT_THROW(registry.gauge("has-dash", "x"), std::logic_error);
  EXPECT_THROW(registry.gauge("ok_name", "x", {"bad-label"}), std::logic_error);
  EXPECT_THROW(registry.gauge("ok_name2", "x", {"__reserved"}), std::logic_error);
  EXPECT_THROW(registry.gauge("ok_name3", "x", {"a", "a"}), std::logic_error);
  EXPECT_THROW(registry.histogram("ok_hist", "x", {"le"}, {1.0}), std::logic_error);
  EXPECT_THROW(registry.histogram("ok_hist2", "x", {}, {1.0, 1.0}), std::logic_error);
  GaugeFamily& gauge = registry.gauge("ok_gauge", "x", {"vehicle"});
  EXPECT_THROW(registry.gauge("ok_gauge", "again"), std::logic_error);
  EXPECT_THROW(gauge.set({}, 1.0), std::logic_error);
  EXPECT_THROW(gauge.set({"a", "b"}, 1.0), std::logic_error);
  CounterFamily& counter = registry.counter("ok_total", "x");
  EXPECT_THROW(counter.increment({}, -1.0), std::logic_error);
}

TEST(MetricsRegistryTest, CollectorsRunAtEveryRender) {
  MetricsRegistry registry;
  GaugeFamily& scrapes = registry.gauge("demo_scrapes", "Renders so far");
  int count = 0;
  registry.addCollector([&] { scrapes.set({}, ++count); });
  EXPECT_NE(registry.render().find("demo_scrapes 1\n"), std::string::npos);
  EXPECT_NE(registry.render().find("demo_scrapes 2\n"), std::string::npos);
}

// The reference parser reads back label values with every character the
// format escapes, help texts with line feeds, and the histogram's shape.
TEST(MetricsRegistryTest, TheReferenceParserReadsThePageBackExactly) {
  MetricsRegistry registry;
  CounterFamily& counter = registry.counter("demo_events_total", "Events\nby \\kind\\", {"kind"});
  GaugeFamily& gauge = registry.gauge("demo_level", "Level", {"vehicle", "note"});
  HistogramFamily& histogram = registry.histogram("demo_duration_seconds", "Durations", {"phase"}, {1.0, 10.0});
  const std::string nasty = "quote \" backslash \\ newline \n end, {braces} =equals";
  counter.increment({nasty}, 3.0);
  gauge.set({"sprayer", "ünïcödé"}, 0.81);
  gauge.set({"manipulator", ""}, std::numeric_limits<double>::infinity());
  histogram.observe({"cure"}, 0.5);
  histogram.observe({"cure"}, 20.0);

  const testing::ParsedMetrics parsed = parseMetricsPage(registry.render());
  ASSERT_TRUE(parsed.parsed) << parsed.error;
  ASSERT_NE(parsed.family("demo_events"), nullptr);
  EXPECT_EQ((*parsed.family("demo_events"))["type"], "counter");
  EXPECT_EQ((*parsed.family("demo_events"))["documentation"], "Events\nby \\kind\\");
  EXPECT_EQ(parsed.value("demo_events_total", {{"kind", nasty}}), 3.0);
  EXPECT_EQ(parsed.value("demo_level", {{"vehicle", "sprayer"}, {"note", "ünïcödé"}}), 0.81);
  const auto infinite = parsed.samples("demo_level");
  ASSERT_EQ(infinite.size(), 2u);
  EXPECT_EQ((*parsed.family("demo_duration_seconds"))["type"], "histogram");
  EXPECT_EQ(parsed.value("demo_duration_seconds_bucket", {{"phase", "cure"}, {"le", "1"}}), 1.0);
  EXPECT_EQ(parsed.value("demo_duration_seconds_bucket", {{"phase", "cure"}, {"le", "+Inf"}}), 2.0);
  EXPECT_EQ(parsed.value("demo_duration_seconds_count", {{"phase", "cure"}}), 2.0);
  EXPECT_EQ(parsed.value("demo_duration_seconds_sum", {{"phase", "cure"}}), 20.5);
}

TEST(MetricsRouteTest, RouteTemplatesNameTheRouteNeverThePath) {
  testing::FakeMissionService service;
  const Router router(service, RouterOptions{});
  const auto routeTemplate = [&](const std::string& target) { return router.routeTemplate(target); };
  EXPECT_EQ(routeTemplate("/metrics"), "/metrics");
  EXPECT_EQ(routeTemplate("/v1/health"), "/v1/health");
  EXPECT_EQ(routeTemplate("/v1/missions?state=queued"), "/v1/missions");
  EXPECT_EQ(routeTemplate("/v1/missions/pier-1"), "/v1/missions/{id}");
  EXPECT_EQ(routeTemplate("/v1/missions/pier-1/events?after=3"), "/v1/missions/{id}/events");
  EXPECT_EQ(routeTemplate("/v1/missions/pier-1/pause"), "/v1/missions/{id}/pause");
  EXPECT_EQ(routeTemplate("/v1/missions/pier-1/explode"), "other");
  EXPECT_EQ(routeTemplate("/v1/fleet/sprayer"), "/v1/fleet/{vehicle}");
  EXPECT_EQ(routeTemplate("/v1/nothing/here"), "other");
  EXPECT_EQ(routeTemplate("/secret/admin.php"), "other");
  EXPECT_EQ(routeTemplate("*"), "other");
  // The dashboard's and the world's routes are entries of the same table.
  EXPECT_EQ(routeTemplate("/v1/world"), "/v1/world");
  EXPECT_EQ(routeTemplate("/"), "/");
  EXPECT_EQ(routeTemplate("/index.html"), "/index.html");
  EXPECT_EQ(routeTemplate("/dashboard/dashboard.js"), "/dashboard/{file}");
  EXPECT_EQ(routeTemplate("/dashboard/no-such-file.js"), "/dashboard/{file}");
  EXPECT_EQ(routeTemplate("/dashboard/"), "other");
}

TEST(MetricsRouteTest, GetMetricsAnswersThePageInTheTextFormatAndTheHookSeesEveryRequest) {
  testing::FakeMissionService service;
  std::vector<RequestRecord> seen;
  RouterOptions options;
  options.metrics_page = [] { return std::string("demo_up 1\n"); };
  options.on_request = [&](const RequestRecord& record) { seen.push_back(record); };
  const Router router(service, options);

  HttpRequest request;
  request.method = "GET";
  request.target = "/metrics";
  const HttpResponse page = router.handle(request);
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/plain; version=0.0.4; charset=utf-8");
  EXPECT_EQ(page.body, "demo_up 1\n");

  request.method = "POST";
  EXPECT_EQ(router.handle(request).status, 405);
  request.method = "GET";
  request.target = "/metrics?x=1";
  EXPECT_EQ(router.handle(request).status, 400);
  request.target = "/v1/missions/nope";
  const int missing = router.handle(request).status;
  request.method = "BREW";
  request.target = "/coffee";
  router.handle(request);

  ASSERT_EQ(seen.size(), 5u);
  EXPECT_EQ(seen[0].route, "/metrics");
  EXPECT_EQ(seen[0].method, "GET");
  EXPECT_EQ(seen[0].status, 200);
  EXPECT_GE(seen[0].seconds, 0.0);
  EXPECT_LT(seen[0].seconds, 1.0);
  EXPECT_EQ(seen[1].status, 405);
  EXPECT_EQ(seen[3].route, "/v1/missions/{id}");
  EXPECT_EQ(seen[3].status, missing);
  EXPECT_EQ(seen[4].method, "other");
  EXPECT_EQ(seen[4].route, "other");
  EXPECT_EQ(seen[4].status, 404);

  // HEAD is counted as HEAD under the GET route's template (the server drops the body).
  request.method = "HEAD";
  request.target = "/dashboard/dashboard.js";
  EXPECT_EQ(router.handle(request).status, 200);
  ASSERT_EQ(seen.size(), 6u);
  EXPECT_EQ(seen[5].method, "HEAD");
  EXPECT_EQ(seen[5].route, "/dashboard/{file}");
  // A refusal answered from the header alone (the body never read) is counted once, there.
  request.method = "PUT";
  request.target = "/v1/missions/m-1";
  request.content_type = "application/json";
  const std::optional<HttpResponse> early = router.refuseBeforeBody(request);
  ASSERT_TRUE(early.has_value());
  EXPECT_EQ(early->status, 405);
  ASSERT_EQ(seen.size(), 7u);
  EXPECT_EQ(seen[6].method, "PUT");
  EXPECT_EQ(seen[6].route, "/v1/missions/{id}");
  EXPECT_EQ(seen[6].status, 405);
  // One that the body decides is not answered, so not counted, until handle().
  request.method = "POST";
  request.target = "/v1/missions";
  EXPECT_FALSE(router.refuseBeforeBody(request).has_value());
  EXPECT_EQ(seen.size(), 7u);
}

TEST(MetricsRouteTest, WithoutAPageMetricsIsNotFound) {
  testing::FakeMissionService service;
  const Router router(service, RouterOptions{});
  HttpRequest request;
  request.method = "GET";
  request.target = "/metrics";
  EXPECT_EQ(router.handle(request).status, 404);
}

TEST(MetricsRouteTest, OverARealSocketTheServerServesTheRegistrysPage) {
  MetricsRegistry registry;
  CounterFamily& requests = registry.counter("demo_http_requests_total", "Requests", {"route", "status"});
  ServerOptions options = testing::testServerOptions();
  options.metrics_page = [&] { return registry.render(); };
  options.on_request = [&](const RequestRecord& record) {
    requests.increment({record.route, std::to_string(record.status)});
  };
  const testing::ServedFake served(options);
  ASSERT_EQ(served.get("/v1/health").status, 200);
  const ClientResponse page = served.get("/metrics");
  ASSERT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, kMetricsContentType);
  const testing::ParsedMetrics parsed = parseMetricsPage(page.body);
  ASSERT_TRUE(parsed.parsed) << parsed.error;
  EXPECT_EQ(parsed.value("demo_http_requests_total", {{"route", "/v1/health"}, {"status", "200"}}), 1.0);
}

}  // namespace
}  // namespace bondline::api
