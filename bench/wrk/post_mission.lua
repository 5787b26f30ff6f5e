-- wrk script: POST /v1/missions with a valid body (the server names each mission;
-- cure_s 300: bondline serve refuses a cure shorter than its world's resin needs).
-- wrk counts answers other than 2xx/3xx in summary.errors.status.
wrk.method = "POST"
wrk.path = "/v1/missions"
wrk.headers["Content-Type"] = "application/json"
wrk.body = '{"site":"pier-wall","force_n":5,"cure_s":300,"worklife_s":600,"sensor":"accelerometer"}'

done = function(summary, latency, requests)
  io.write(string.format("answers other than 2xx/3xx: %d\n", summary.errors.status))
end
