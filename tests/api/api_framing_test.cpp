// The HTTP framing and conventions, on real sockets (issue 15): media types
// parsed per RFC 9110, transfer codings, repeated headers and JSON keys, Host,
// absolute-form targets, HEAD, the bearer scheme, the order of the checks,
// "Expect: 100-continue" and the header limit. Every refused request changes
// nothing.
#include <gmock/gmock.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>

#include "support/api_test_support.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using nlohmann::json;
using std::chrono::milliseconds;

// A whole POST /v1/missions in raw bytes, with `headers` ("Name: value\r\n" each) added.
std::string rawPost(const std::string& headers, const std::string& body, const std::string& target = "/v1/missions") {
  return "POST " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n" + headers +
         "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

std::string jsonPost(const std::string& body, const std::string& extra_headers = {}) {
  return rawPost("Content-Type: application/json\r\n" + extra_headers, body);
}

// The body of the first response in raw bytes, parsed (null when it is not JSON).
json rawBody(const std::string& raw) {
  const std::size_t end = raw.find("\r\n\r\n");
  if (end == std::string::npos) return nullptr;
  const json body = json::parse(raw.substr(end + 4), nullptr, false);
  return body.is_discarded() ? json() : body;
}

// The value of a header in the first response in raw bytes ("" when absent).
std::string rawHeader(const std::string& raw, const std::string& name) {
  const std::string head = raw.substr(0, raw.find("\r\n\r\n"));
  std::string lower_head = head;
  std::string lower_name = name;
  for (std::string* text : {&lower_head, &lower_name}) {
    for (char& c : *text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  const std::size_t at = lower_head.find("\r\n" + lower_name + ":");
  if (at == std::string::npos) return {};
  std::size_t start = at + 3 + name.size();
  while (start < head.size() && head[start] == ' ') ++start;
  return head.substr(start, head.find("\r\n", start) - start);
}

TEST(ApiFraming, MediaTypesAreParsedPerRfc9110) {
  ServedFake fake;
  const api::HttpClient client = fake.client();
  const std::string body = validMissionRequest().dump();
  for (const char* refused : {"application/js on", "application /json", "application/json; charset=latin-1",
                              "application/json; charset", "application/json; charset=\"utf-8",
                              "application/json, text/plain", "application/json; charset=utf-8; charset=utf-8"}) {
    const api::ClientResponse answer = client.request("POST", "/v1/missions", body, refused);
    EXPECT_EQ(answer.status, 415) << "'" << refused << "'";
    EXPECT_EQ(bodyOf(answer)["error"], "unsupported_media_type") << refused;
  }
  EXPECT_THAT(bodyOf(client.request("POST", "/v1/missions", body, "application/js on"))["message"].get<std::string>(),
              HasSubstr("not a valid media type"));
  EXPECT_EQ(fake.service.missionCount(), 0u);
  int created = 0;
  for (const char* accepted : {"application/json", "APPLICATION/JSON", "application/json;charset=utf-8",
                               "application/json ; charset=\"UTF-8\"", "application/json; version=1"}) {
    EXPECT_EQ(client.request("POST", "/v1/missions", body, accepted).status, 201) << "'" << accepted << "'";
    ++created;
  }
  EXPECT_EQ(fake.service.missionCount(), static_cast<std::size_t>(created));
}

TEST(ApiFraming, UnsupportedTransferCodingIs501AndTheBodyIsNotRead) {
  ServedFake fake;
  const std::string body = validMissionRequest().dump();
  const std::string chunk = [&] {
    char size[16];
    std::snprintf(size, sizeof size, "%zx", body.size());
    return std::string(size) + "\r\n" + body + "\r\n0\r\n\r\n";
  }();
  const std::string head = "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n";
  const std::string gzip = exchangeRaw(fake.port, head + "Transfer-Encoding: gzip, chunked\r\n\r\n" + chunk);
  EXPECT_EQ(statusOf(gzip), 501) << gzip;
  EXPECT_THAT(rawBody(gzip)["message"].get<std::string>(), HasSubstr("transfer coding 'gzip' is not supported"));
  // Split over two fields, it is the same list.
  const std::string split = exchangeRaw(fake.port, head + "Transfer-Encoding: deflate\r\nTransfer-Encoding: chunked\r\n\r\n" + chunk);
  EXPECT_EQ(statusOf(split), 501) << split;
  EXPECT_EQ(fake.service.missionCount(), 0u);
  // Plain chunked still works.
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, head + "Transfer-Encoding: chunked\r\nConnection: close\r\n\r\n" + chunk)), 201);
  EXPECT_EQ(fake.service.missionCount(), 1u);
}

TEST(ApiFraming, TwoContentTypeHeadersAre400NamingTheHeader) {
  ServedFake fake;
  const std::string body = validMissionRequest().dump();
  const std::string twice =
      exchangeRaw(fake.port, rawPost("Content-Type: application/json\r\nContent-Type: text/plain\r\n", body));
  EXPECT_EQ(statusOf(twice), 400) << twice;
  EXPECT_EQ(rawBody(twice)["fields"][0]["field"], "Content-Type");
  EXPECT_THAT(rawBody(twice)["fields"][0]["reason"].get<std::string>(), HasSubstr("given 2 times"));
  EXPECT_EQ(fake.service.missionCount(), 0u);
}

TEST(ApiFraming, DuplicateJsonKeysAnywhereInTheBodyAre400) {
  ServedFake fake;
  const std::string top = R"({"site":"pier-wall","force_n":50,"cure_s":30,"worklife_s":600,"sensor":"a","force_n":5})";
  const std::string top_answer = exchangeRaw(fake.port, jsonPost(top));
  EXPECT_EQ(statusOf(top_answer), 400) << top_answer;
  EXPECT_EQ(rawBody(top_answer)["fields"][0]["field"], "force_n");
  EXPECT_THAT(rawBody(top_answer)["fields"][0]["reason"].get<std::string>(), HasSubstr("given twice"));
  const std::string nested = R"({"site":{"point":[6,0,3],"normal":[-1,0,0],"point":[6,0,2]},"force_n":5,"cure_s":30,)"
                             R"("worklife_s":600,"sensor":"a","hints":{"approach_speed_mps":0.2,"approach_speed_mps":1}})";
  const std::string nested_answer = exchangeRaw(fake.port, jsonPost(nested));
  EXPECT_EQ(statusOf(nested_answer), 400) << nested_answer;
  EXPECT_EQ(rawBody(nested_answer)["fields"][0]["field"], "site.point");
  const std::string in_hints = R"({"site":"pier-wall","force_n":5,"cure_s":30,"worklife_s":600,"sensor":"a",)"
                               R"("hints":{"approach_speed_mps":0.2,"approach_speed_mps":1}})";
  EXPECT_EQ(rawBody(exchangeRaw(fake.port, jsonPost(in_hints)))["fields"][0]["field"], "hints.approach_speed_mps");
  // The same key in two different objects is fine.
  const std::string distinct = R"({"site":"pier-wall","force_n":5,"cure_s":30,"worklife_s":600,"sensor":"a",)"
                               R"("hints":{"approach_speed_mps":0.2}})";
  EXPECT_EQ(fake.service.missionCount(), 0u);
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, jsonPost(distinct))), 201);
}

TEST(ApiFraming, MissingOrRepeatedHostIs400AndAForeignHostIs421) {
  ServedFake fake;
  const std::string missing = exchangeRaw(fake.port, "GET /v1/health HTTP/1.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(statusOf(missing), 400) << missing;
  EXPECT_EQ(rawBody(missing)["fields"][0]["field"], "Host");
  const std::string twice =
      exchangeRaw(fake.port, "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(statusOf(twice), 400) << twice;
  EXPECT_THAT(rawBody(twice)["message"].get<std::string>(), HasSubstr("given 2 times"));
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, "GET /v1/health HTTP/1.1\r\nHost: a b\r\nConnection: close\r\n\r\n")), 400);
  // DNS rebinding: a page of evil.example whose name now points here.
  const std::string body = validMissionRequest().dump();
  const std::string foreign =
      exchangeRaw(fake.port, "POST /v1/missions HTTP/1.1\r\nHost: evil.example:" + std::to_string(fake.port) +
                                 "\r\nContent-Type: application/json\r\nConnection: close\r\nContent-Length: " +
                                 std::to_string(body.size()) + "\r\n\r\n" + body);
  EXPECT_EQ(statusOf(foreign), 421) << foreign;
  EXPECT_THAT(rawBody(foreign)["message"].get<std::string>(), HasSubstr("'evil.example'"));
  EXPECT_EQ(fake.service.missionCount(), 0u);
  for (const char* host : {"127.0.0.1", "localhost:8080", "LocalHost", "[::1]:80"}) {
    const std::string answer =
        exchangeRaw(fake.port, std::string("GET /v1/health HTTP/1.1\r\nHost: ") + host + "\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(statusOf(answer), 200) << host;
  }
  // HTTP/1.0 needs no Host.
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, "GET /v1/health HTTP/1.0\r\n\r\n")), 200);
}

TEST(ApiFraming, AllowedHostsAreConfigurable) {
  api::ServerOptions options = testServerOptions();
  options.allowed_hosts = {"bridge.example"};
  ServedFake fake(options);
  const auto health = [&](const std::string& host) {
    return statusOf(exchangeRaw(fake.port, "GET /v1/health HTTP/1.1\r\nHost: " + host + "\r\nConnection: close\r\n\r\n"));
  };
  EXPECT_EQ(health("bridge.example:8080"), 200);
  EXPECT_EQ(health("127.0.0.1"), 421);
  options.allowed_hosts = {"*"};
  ServedFake any(options);
  EXPECT_EQ(statusOf(exchangeRaw(any.port, "GET /v1/health HTTP/1.1\r\nHost: whatever\r\nConnection: close\r\n\r\n")), 200);
}

TEST(ApiFraming, AbsoluteFormTargetsAreAcceptedAndTheirAuthorityIsChecked) {
  ServedFake fake;
  const std::string port = std::to_string(fake.port);
  const std::string absolute = exchangeRaw(
      fake.port, "GET http://127.0.0.1:" + port + "/v1/missions?state=queued HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(statusOf(absolute), 200) << absolute;
  EXPECT_TRUE(rawBody(absolute).contains("missions"));
  // No path: the root, read as "/" (the dashboard's page).
  const std::string root = exchangeRaw(fake.port, "GET HTTP://localhost:" + port +
                                                      " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(statusOf(root), 200) << root;
  EXPECT_EQ(rawHeader(root, "Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(root.find("<html"), std::string::npos) << root;
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, "GET http://evil.example/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                                            "Connection: close\r\n\r\n")),
            421);
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, "GET ftp://127.0.0.1/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                                            "Connection: close\r\n\r\n")),
            400);
}

TEST(ApiFraming, HeadAnswersWhereGetDoesWithTheSameHeadersAndNoBody) {
  ServedFake fake;
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  for (const char* target : {"/v1/health", "/v1/missions", "/v1/missions/m-1", "/v1/fleet", "/v1/fleet/sprayer",
                             "/v1/openapi.json", "/v1/missions/nope", "/v1/world", "/", "/index.html",
                             "/dashboard/dashboard.js", "/dashboard/dashboard.css", "/metrics"}) {
    SCOPED_TRACE(target);
    // HEAD then GET on one kept-alive connection: the GET must still parse.
    const std::string both = exchangeRaw(fake.port, std::string("HEAD ") + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n" +
                                                        "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    const std::size_t second = both.find("HTTP/1.1", 1);
    ASSERT_NE(second, std::string::npos) << both;
    const std::string head = both.substr(0, second);
    const std::string get = both.substr(second);
    EXPECT_EQ(statusOf(head), statusOf(get));
    EXPECT_EQ(head.substr(head.find("\r\n\r\n") + 4), "") << "HEAD has no body";
    EXPECT_EQ(rawHeader(head, "Content-Length"), rawHeader(get, "Content-Length"));
    EXPECT_EQ(rawHeader(head, "Content-Type"), rawHeader(get, "Content-Type"));
    EXPECT_NE(rawHeader(get, "Content-Length"), "0");
  }
  // A POST-only resource: 405 with Allow, and still no body.
  const std::string refused = exchangeRaw(fake.port, "HEAD /v1/missions/m-1/pause HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(statusOf(refused), 405);
  EXPECT_EQ(rawHeader(refused, "Allow"), "POST");
  EXPECT_EQ(refused.substr(refused.find("\r\n\r\n") + 4), "");
  // An event stream: its header, and no stream.
  const std::string events = exchangeRaw(fake.port, "HEAD /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(statusOf(events), 200);
  EXPECT_EQ(rawHeader(events, "Content-Type"), "text/event-stream");
  EXPECT_EQ(events.substr(events.find("\r\n\r\n") + 4), "");
}

TEST(ApiFraming, TheBearerSchemeIsCaseInsensitiveAndAuthComesBeforeTheQuery) {
  api::ServerOptions options = testServerOptions();
  options.bearer_token = "s3cret";
  ServedFake fake(options);
  const std::string body = validMissionRequest().dump();
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, jsonPost(body, "Authorization: bearer s3cret\r\n"))), 201);
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, jsonPost(body, "Authorization: BEARER   s3cret\r\n"))), 201);
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, jsonPost(body, "Authorization: Basic s3cret\r\n"))), 401);
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, jsonPost(body, "Authorization: Bearers3cret\r\n"))), 401);
  EXPECT_EQ(fake.service.missionCount(), 2u);
  // Without the token, a bad query is not the first thing the client learns.
  const std::string anonymous =
      exchangeRaw(fake.port, rawPost("Content-Type: application/json\r\n", body, "/v1/missions?colour=red"));
  EXPECT_EQ(statusOf(anonymous), 401) << anonymous;
  EXPECT_EQ(rawHeader(anonymous, "WWW-Authenticate"), "Bearer realm=\"bondline\"");
  const std::string with_token =
      exchangeRaw(fake.port, rawPost("Content-Type: application/json\r\nAuthorization: Bearer s3cret\r\n", body,
                                     "/v1/missions?colour=red"));
  EXPECT_EQ(statusOf(with_token), 400);
  EXPECT_EQ(fake.service.missionCount(), 2u);
}

TEST(ApiFraming, ReadsCanBeProtectedByTheTokenButHealthStaysOpen) {
  api::ServerOptions options = testServerOptions();
  options.bearer_token = "s3cret";
  options.protect_reads = true;
  options.metrics_page = [] { return std::string("demo_up 1\n"); };
  ServedFake fake(options);
  for (const char* target :
       {"/v1/missions", "/v1/missions/m-1", "/v1/fleet", "/v1/events", "/v1/openapi.json", "/v1/world", "/metrics"}) {
    const api::ClientResponse anonymous = fake.get(target);
    EXPECT_EQ(anonymous.status, 401) << target;
    EXPECT_EQ(anonymous.header("WWW-Authenticate"), "Bearer realm=\"bondline\"") << target;
  }
  EXPECT_EQ(fake.get("/v1/health").status, 200);
  EXPECT_EQ(fake.client("s3cret").request("GET", "/v1/missions").status, 200);
  EXPECT_EQ(fake.client("s3cret").request("GET", "/v1/fleet").status, 200);
  const api::ClientResponse metrics = fake.client("s3cret").request("GET", "/metrics");
  EXPECT_EQ(metrics.status, 200);
  EXPECT_EQ(metrics.body, "demo_up 1\n");
  // The dashboard's files hold no data and must load before the token is typed into the page.
  for (const char* target : {"/", "/index.html", "/dashboard/dashboard.js"}) {
    const api::ClientResponse page = fake.get(target);
    EXPECT_EQ(page.status, 200) << target;
    EXPECT_FALSE(page.body.empty()) << target;
  }
  EXPECT_EQ(fake.get("/dashboard/nothing.js").status, 404);
}

TEST(ApiFraming, ExpectContinueIsAnsweredWithTheFinalStatusWhenTheHeaderAlreadyFails) {
  api::ServerOptions options = testServerOptions();
  options.bearer_token = "s3cret";
  ServedFake fake(options);
  struct Case {
    const char* what;
    std::string header;
    int status;
  };
  const std::string body = validMissionRequest().dump();
  const std::string length = "Content-Length: " + std::to_string(body.size()) + "\r\n";
  for (const Case& given : std::vector<Case>{
           {"no token", "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n", 401},
           {"not JSON", "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer s3cret\r\nContent-Type: text/plain\r\n", 415},
           {"no such path", "POST /v1/nothing HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n", 404},
           {"wrong method", "PUT /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n", 405},
           {"foreign host", "POST /v1/missions HTTP/1.1\r\nHost: evil.example\r\nContent-Type: application/json\r\n", 421},
       }) {
    SCOPED_TRACE(given.what);
    const int socket = connectLoopback(fake.port);
    ASSERT_GE(socket, 0);
    ASSERT_TRUE(sendAll(socket, given.header + "Expect: 100-continue\r\n" + length + "\r\n"));
    // The final answer comes at once, without the body, and no "100 Continue" before it.
    const std::string answer = readUntilClosed(socket, milliseconds(1500));
    ::close(socket);
    EXPECT_EQ(statusOf(answer), given.status) << answer;
    EXPECT_THAT(answer, Not(HasSubstr("100 Continue")));
  }
  EXPECT_EQ(fake.service.missionCount(), 0u);
}

TEST(ApiFraming, TheHeaderLimitHoldsWhenTheWholeHeaderComesInOneWrite) {
  ServedFake fake;  // 8 KiB
  for (const std::size_t filler : {12u * 1024u, 8u * 1024u + 100u}) {
    const std::string header = "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nX-Filler: " +
                               std::string(filler, 'a') + "\r\nContent-Length: " +
                               std::to_string(validMissionRequest().dump().size()) + "\r\n\r\n" + validMissionRequest().dump();
    const int socket = connectLoopback(fake.port);
    ASSERT_GE(socket, 0);
    ASSERT_TRUE(sendAll(socket, header));  // one send: the whole header in the server's first read
    const std::string answer = readUntilClosed(socket, milliseconds(2000));
    ::close(socket);
    EXPECT_EQ(statusOf(answer), 431) << filler;
  }
  // A long target and long fields, each under the limit, together over it.
  const std::string split = "GET /v1/missions/" + std::string(6 * 1024, 'b') + " HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Filler: " +
                            std::string(6 * 1024, 'a') + "\r\nConnection: close\r\n\r\n";
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, split)), 431);
  EXPECT_EQ(fake.service.missionCount(), 0u);
  // Behind a request with a body, in the same write: reading that body takes
  // the whole next header into the buffer before it is parsed.
  const std::string body = validMissionRequest().dump();
  const std::string first = "POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                            "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  const std::string answers = exchangeRaw(fake.port, first + split);
  EXPECT_EQ(statusOf(answers), 201);
  const std::size_t second = answers.find("HTTP/1.1", 1);
  ASSERT_NE(second, std::string::npos) << answers;
  EXPECT_EQ(statusOf(answers.substr(second)), 431) << answers.substr(second, 200);
  EXPECT_EQ(fake.service.missionCount(), 1u);
  // Many short fields.
  std::string many = "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n";
  for (int i = 0; i < 300; ++i) many += "X-Field-" + std::to_string(i) + ": " + std::string(30, 'v') + "\r\n";
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, many + "\r\n")), 431);
  // Just under the limit is fine.
  const std::string fits = "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nX-Filler: " +
                           std::string(7 * 1024, 'a') + "\r\n\r\n";
  EXPECT_EQ(statusOf(exchangeRaw(fake.port, fits)), 200);
}

}  // namespace
}  // namespace bondline::testing
