// pickplace serve: the browser studio and its JSON API on http://127.0.0.1:8080.
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>

#include <iostream>
#include <thread>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "studio/server.hpp"
#include "studio/studio.hpp"

namespace pickplace::cli {
namespace {

struct ServeOptions {
  std::string task;
  std::string robot;
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string web_root;
  std::size_t max_body_kib = 4096;
  bool log = false;
};

void runServe(const ServeOptions& options) {
  studio::StudioConfig config;
  config.robot = options.robot;
  config.tip = urdfOptions().tip;
  config.mesh_paths = urdfOptions().mesh_paths;
  (void)loadRobotOrDie(options.robot);  // its warnings on stderr before the studio starts
  config.task_file = options.task;
  config.web_root = options.web_root;
  config.max_body_bytes = options.max_body_kib * 1024;
  const studio::Studio studio = orDie(studio::Studio::create(config));

  // SIGINT/SIGTERM go to one thread that stops the server; every other thread (the server's
  // workers start below) inherits the blocked mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  studio::Server server(studio, {options.host, options.port, options.log, 4});
  if (auto bound = server.bind(); !bound) die(bound.error().message, kExitFailure);

  const std::string url_host = options.host == "0.0.0.0" ? "127.0.0.1" : options.host;
  std::cout << fmt::format("pickplace studio: http://{}:{}/\n", url_host, server.port());
  std::cout << fmt::format("  robot {}, task {}, web bundle {}; Ctrl-C stops\n", options.robot,
                           options.task.empty() ? "default program" : options.task,
                           options.web_root.empty() ? "embedded" : options.web_root);
  if (options.host != "127.0.0.1" && options.host != "localhost" && options.host != "::1") {
    std::cout << fmt::format("  warning: listening on {}: reachable from other machines\n",
                             options.host);
  }
  std::cout.flush();

  std::thread stopper([&server, signals] {
    int received = 0;
    sigwait(&signals, &received);
    server.stop();
  });
  server.run();
  // run() can also end on its own (socket error): wake the stopper so it can be joined.
  pthread_kill(stopper.native_handle(), SIGTERM);
  stopper.join();
  std::cout << "pickplace studio: stopped\n";
}

}  // namespace

void addServeCommand(CLI::App& app) {
  auto* serve = app.add_subcommand(
      "serve",
      "the browser studio: 3D view, jog, program, playback, plots (http://127.0.0.1:8080)");
  auto options = std::make_shared<ServeOptions>();
  serve->add_option("TASK", options->task, "task file (YAML) to open; default: the default program")
      ->check(CLI::ExistingFile);
  addRobotOption(*serve, options->robot);
  serve->add_option("--host", options->host, "address to listen on (127.0.0.1: this machine only)")
      ->capture_default_str();
  serve->add_option("--port", options->port, "port to listen on; 0 picks a free one")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  serve
      ->add_option("--web-root", options->web_root,
                   "serve the web files from this folder instead of the embedded bundle")
      ->check(CLI::ExistingDirectory);
  serve->add_option("--max-body-kib", options->max_body_kib, "largest request body accepted [KiB]")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 20));
  serve->add_flag("--log", options->log, "print one line per request on stderr");
  serve->callback([options] { runServe(*options); });
}

}  // namespace pickplace::cli
