// The dashboard's files over real HTTP on 127.0.0.1 (issue 17): `/` is the
// page, every file it loads is built in and served with its content type, an
// ETag and revalidation, a browser holding the current version gets 304, and
// the page names nothing outside this origin. GET /v1/world and its view.
#include <gmock/gmock.h>

#include <regex>
#include <set>

#include "bondline/api/world_view.hpp"
#include "support/api_test_support.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using nlohmann::json;

// Every src= and href= of the page.
std::vector<std::string> referencedUrls(const std::string& page) {
  std::vector<std::string> urls;
  const std::regex attribute(R"re((?:src|href)="([^"]*)")re");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), attribute); it != std::sregex_iterator(); ++it) {
    urls.push_back((*it)[1].str());
  }
  return urls;
}

TEST(ApiDashboard, TheRootIsThePageWithRevalidationAndASameOriginPolicy) {
  ServedFake fake;
  const api::ClientResponse page = fake.get("/");
  ASSERT_EQ(page.status, 200) << page.body;
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_THAT(page.body, HasSubstr("<title>Bondline</title>"));
  EXPECT_THAT(page.header("ETag"), StartsWith("\""));
  EXPECT_EQ(page.header("ETag").size(), 22u) << "a quoted 20-digit SHA-256 prefix";
  EXPECT_EQ(page.header("Cache-Control"), "no-cache");
  EXPECT_EQ(page.header("X-Content-Type-Options"), "nosniff");
  const std::string policy = page.header("Content-Security-Policy");
  EXPECT_THAT(policy, HasSubstr("default-src 'self'"));
  EXPECT_THAT(policy, HasSubstr("connect-src 'self'"));
  EXPECT_THAT(policy, HasSubstr("script-src 'self';"));
  EXPECT_EQ(fake.get("/index.html").body, page.body);
}

TEST(ApiDashboard, EveryFileThePageLoadsIsBuiltInWithItsContentTypeAndNoneIsRemote) {
  ServedFake fake;
  const std::string page = fake.get("/").body;
  const std::vector<std::string> urls = referencedUrls(page);
  ASSERT_GE(urls.size(), 5u) << page;
  std::set<std::string> content_types;
  for (const std::string& url : urls) {
    if (url.rfind("data:", 0) == 0) continue;  // the empty favicon
    EXPECT_EQ(url.find("//"), std::string::npos) << url << ": the page loads nothing from another origin";
    EXPECT_THAT(url, StartsWith("dashboard/"));
    const api::ClientResponse file = fake.get("/" + url);
    ASSERT_EQ(file.status, 200) << url << ": " << file.body;
    EXPECT_FALSE(file.body.empty()) << url;
    EXPECT_FALSE(file.header("ETag").empty()) << url;
    EXPECT_EQ(file.header("Cache-Control"), "no-cache") << url;
    content_types.insert(file.content_type);
    if (url.ends_with(".js")) {
      EXPECT_EQ(file.content_type, "text/javascript; charset=utf-8") << url;
    } else {
      EXPECT_EQ(file.content_type, "text/css; charset=utf-8") << url;
    }
  }
  EXPECT_EQ(content_types, (std::set<std::string>{"text/javascript; charset=utf-8", "text/css; charset=utf-8"}));
  // The plotting library is Debian's Chart.js, built in whole.
  const api::ClientResponse chart = fake.get("/dashboard/chart.min.js");
  EXPECT_THAT(chart.body.substr(0, 200), HasSubstr("Chart.js v"));
  EXPECT_GT(chart.body.size(), 100'000u);
}

TEST(ApiDashboard, TheCurrentVersionIsAnswered304AndAnOtherVersionInFull) {
  ServedFake fake;
  const api::HttpClient client = fake.client();
  const api::ClientResponse first = client.request("GET", "/dashboard/dashboard.js");
  ASSERT_EQ(first.status, 200);
  const std::string etag = first.header("ETag");
  for (const std::string& given : {etag, "W/" + etag, "\"0123\", " + etag, std::string("*")}) {
    const api::ClientResponse again = client.request("GET", "/dashboard/dashboard.js", {}, {}, {{"If-None-Match", given}});
    EXPECT_EQ(again.status, 304) << "If-None-Match: " << given;
    EXPECT_TRUE(again.body.empty());
    EXPECT_EQ(again.header("ETag"), etag);
  }
  const api::ClientResponse other = client.request("GET", "/dashboard/dashboard.js", {}, {}, {{"If-None-Match", "\"0123\""}});
  EXPECT_EQ(other.status, 200);
  EXPECT_EQ(other.body, first.body);
  // Each file has its own tag.
  EXPECT_NE(client.request("GET", "/dashboard/dashboard.css").header("ETag"), etag);
}

TEST(ApiDashboard, UnknownFilesAre404AndOtherMethods405) {
  ServedFake fake;
  const api::ClientResponse missing = fake.get("/dashboard/nothing.js");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(bodyOf(missing).value("error", ""), "not_found");
  EXPECT_EQ(fake.get("/dashboard/").status, 404);
  EXPECT_EQ(fake.get("/dashboard/dashboard.js/x").status, 404);
  const api::ClientResponse posted = fake.client().request("POST", "/", "{}");
  EXPECT_EQ(posted.status, 405);
  EXPECT_EQ(posted.header("Allow"), "GET, HEAD");
  EXPECT_EQ(fake.service.mutations(), 0);
}

TEST(ApiDashboard, AServiceThatDescribesNoWorldAnswers404) {
  ServedFake fake;
  const api::ClientResponse world = fake.get("/v1/world");
  EXPECT_EQ(world.status, 404);
  EXPECT_THAT(bodyOf(world).value("message", ""), HasSubstr("no world"));
  EXPECT_EQ(fake.client().request("POST", "/v1/world", "{}").status, 405);
  EXPECT_EQ(fake.get("/v1/world?x=1").status, 400);
}

TEST(WorldView, ShowsTheBridgeSitesResinAndVehicles) {
  api::WorldDescription world;
  BridgeElement girder{"girder", Vector3(1.0, 2.5, 7.6), Vector3(3.0, 0.8, 0.6),
                       Quaternion(Eigen::AngleAxisd(0.5, Vector3::UnitY())), {}};
  girder.material.color = Vector3(0.5, 0.4, 0.3);
  world.bridge.push_back(girder);
  world.bond.force_min_n = 2.0;
  world.bond.force_max_n = 20.0;
  world.bond.cure_s = 120.0;
  world.sites.push_back({"pier-wall", Vector3(6.0, 0.0, 3.0), -Vector3::UnitX(), "the wall"});
  world.vehicles.push_back({"sprayer", VehicleType::sprayer, Vector3(0.0, 2.0, 0.0)});
  const json view = api::worldView(world);

  ASSERT_EQ(view["bridge"].size(), 1u);
  const json& element = view["bridge"][0];
  EXPECT_EQ(element["name"], "girder");
  EXPECT_EQ(element["center"], json::array({1.0, 2.5, 7.6}));
  EXPECT_EQ(element["size"], json::array({3.0, 0.8, 0.6}));
  EXPECT_NEAR(element["orientation_wxyz"][0].get<double>(), std::cos(0.25), 1e-12);
  EXPECT_NEAR(element["orientation_wxyz"][2].get<double>(), std::sin(0.25), 1e-12);
  EXPECT_EQ(element["color"], json::array({0.5, 0.4, 0.3}));
  EXPECT_EQ(view["sites"][0]["name"], "pier-wall");
  EXPECT_EQ(view["sites"][0]["normal"], json::array({-1.0, 0.0, 0.0}));
  EXPECT_EQ(view["sites"][0]["description"], "the wall");
  EXPECT_EQ(view["bond"]["force_min_n"], 2.0);
  EXPECT_EQ(view["bond"]["force_max_n"], 20.0);
  EXPECT_EQ(view["bond"]["cure_s"], 120.0);
  EXPECT_EQ(view["vehicles"][0], json({{"vehicle_id", "sprayer"}, {"type", "sprayer"},
                                       {"start_position", {0.0, 2.0, 0.0}}}));
}

}  // namespace
}  // namespace bondline::testing
