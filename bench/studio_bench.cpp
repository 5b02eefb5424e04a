// The studio's edit round trip: POST /api/plan of the default program, the answer parsed, as
// the browser does on every edit (target: under 20 ms). Over HTTP on loopback (the real server
// on an ephemeral port) and through Studio::handle alone (no sockets), to tell the two apart.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "pickplace/formats/plan_json.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"
#include "studio/server.hpp"
#include "studio/studio.hpp"
// Last: httplib.h brings <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace {

using pickplace::studio::Request;
using pickplace::studio::Server;
using pickplace::studio::ServerOptions;
using pickplace::studio::Studio;
using pickplace::studio::StudioConfig;

const Studio& benchStudio() {
  static const Studio studio = *Studio::create(StudioConfig{});
  return studio;
}

void checkAnswer(benchmark::State& state, int status, const std::string& body) {
  if (status != 200) {
    state.SkipWithError("POST /api/plan failed");
    return;
  }
  const nlohmann::json answer = nlohmann::json::parse(body);
  benchmark::DoNotOptimize(answer["cycle_time_s"].get<double>());
}

/// path: "/api/plan" (every sample, 1 ms apart) or "/api/plan?max_samples=1000&decimals=6" (what
/// the studio's page asks for on every edit).
void planRoundTripHttp(benchmark::State& state, const char* path) {
  Server server(benchStudio(), ServerOptions{"127.0.0.1", 0, false, 2});
  if (!server.bind()) {
    state.SkipWithError("cannot bind a loopback port");
    return;
  }
  std::thread thread([&] { server.run(); });
  httplib::Client client("127.0.0.1", server.port());
  // As a browser does: a kept-alive connection without Nagle's algorithm (Chromium and Firefox
  // set TCP_NODELAY; without it httplib's client sends the body after the headers only once
  // the server's delayed ACK comes, ~40 ms later), offering every encoding it can read.
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);
  client.set_default_headers({{"Accept-Encoding", "gzip, deflate, br"}});
  client.set_read_timeout(30);
  auto warm = client.Get("/api/health");
  for (int attempt = 0; attempt < 200 && !warm; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    warm = client.Get("/api/health");
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto response = client.Post(path, "{}", "application/json");
    if (!response) {
      state.SkipWithError("no answer");
      break;
    }
    bytes = response->body.size();
    checkAnswer(state, response->status, response->body);
  }
  state.counters["answer_bytes"] = static_cast<double>(bytes);
  server.stop();
  thread.join();
}
void BM_StudioPlanRoundTripHttp(benchmark::State& state) {
  planRoundTripHttp(state, "/api/plan");
}
BENCHMARK(BM_StudioPlanRoundTripHttp)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_StudioPlanRoundTripHttpAsThePage(benchmark::State& state) {
  planRoundTripHttp(state, "/api/plan?max_samples=1000&decimals=6");
}
BENCHMARK(BM_StudioPlanRoundTripHttpAsThePage)->Unit(benchmark::kMillisecond)->MinTime(1.0);

/// 8 browsers at once, each on its own kept-alive connection, against the server's 4 workers:
/// `requests` each per iteration of `path` (POST {} when `post`), requests/s and the p99 latency.
void concurrentClients(benchmark::State& state, const char* path, bool post, int requests) {
  constexpr int kClients = 8;
  Server server(benchStudio(), ServerOptions{"127.0.0.1", 0, false, 4});
  if (!server.bind()) {
    state.SkipWithError("cannot bind a loopback port");
    return;
  }
  std::thread thread([&] { server.run(); });
  std::vector<double> latencies_ms;
  std::size_t failures = 0;
  for (auto _ : state) {
    std::vector<std::vector<double>> per_client(kClients);
    std::vector<std::size_t> failed(kClients, 0);
    std::vector<std::thread> clients;
    for (std::size_t c = 0; c < kClients; ++c) {
      clients.emplace_back([&, c] {
        httplib::Client client("127.0.0.1", server.port());
        client.set_keep_alive(true);
        client.set_tcp_nodelay(true);
        client.set_read_timeout(60);
        for (int i = 0; i < requests; ++i) {
          const auto start = std::chrono::steady_clock::now();
          auto response = post ? client.Post(path, "{}", "application/json") : client.Get(path);
          const std::chrono::duration<double, std::milli> took =
              std::chrono::steady_clock::now() - start;
          if (!response || response->status != 200) ++failed[c];
          per_client[c].push_back(took.count());
        }
      });
    }
    for (auto& client : clients) client.join();
    for (std::size_t c = 0; c < kClients; ++c) {
      latencies_ms.insert(latencies_ms.end(), per_client[c].begin(), per_client[c].end());
      failures += failed[c];
    }
  }
  server.stop();
  thread.join();
  if (failures > 0) state.SkipWithError("some requests failed");
  std::sort(latencies_ms.begin(), latencies_ms.end());
  if (!latencies_ms.empty()) {
    state.counters["p99_ms"] = latencies_ms[latencies_ms.size() * 99 / 100];
  }
  state.counters["requests_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * kClients * requests), benchmark::Counter::kIsRate);
}
/// The page's plan request (the "8 clients x 500 plans": 50 each per iteration here).
void BM_StudioPlanHttp8Clients(benchmark::State& state) {
  concurrentClients(state, "/api/plan?max_samples=1000&decimals=6", true, 50);
}
BENCHMARK(BM_StudioPlanHttp8Clients)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
/// The server's own cost: GET /api/health, 500 each per iteration.
void BM_StudioHealthHttp8Clients(benchmark::State& state) {
  concurrentClients(state, "/api/health", false, 500);
}
BENCHMARK(BM_StudioHealthHttp8Clients)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_StudioPlanHandle(benchmark::State& state) {
  Request request;
  request.method = "POST";
  request.path = "/api/plan";
  request.body = "{}";
  for (auto _ : state) {
    const auto response = benchStudio().handle(request);
    checkAnswer(state, response.status, response.body);
  }
}
BENCHMARK(BM_StudioPlanHandle)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_StudioPlanHandleAsThePage(benchmark::State& state) {
  Request request;
  request.method = "POST";
  request.path = "/api/plan";
  request.query = {{"max_samples", "1000"}, {"decimals", "6"}};
  request.body = "{}";
  for (auto _ : state) {
    const auto response = benchStudio().handle(request);
    checkAnswer(state, response.status, response.body);
  }
}
BENCHMARK(BM_StudioPlanHandleAsThePage)->Unit(benchmark::kMillisecond)->MinTime(1.0);

/// The answer's text alone (report, thinned and rounded samples) of a plan made once: what
/// POST /api/plan spends between planning and sending.
void BM_StudioPlanAnswerTextAsThePage(benchmark::State& state) {
  const pickplace::Plan plan = *pickplace::planTaskText("", "<default program>");
  pickplace::PlanJsonOptions options;
  options.max_samples = 1000;
  options.sample_decimals = 6;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = pickplace::planToJsonText(plan, options);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["answer_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_StudioPlanAnswerTextAsThePage)->Unit(benchmark::kMillisecond);

void BM_StudioPlanAnswerTextFull(benchmark::State& state) {
  const pickplace::Plan plan = *pickplace::planTaskText("", "<default program>");
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = pickplace::planToJsonText(plan);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["answer_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_StudioPlanAnswerTextFull)->Unit(benchmark::kMillisecond);

}  // namespace
