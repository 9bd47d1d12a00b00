#include "sph/server/server.hpp"

#include <omp.h>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <atomic>
#include <csignal>
#include <map>
#include <optional>
#include <thread>

#include "asio.hpp"
#include "session.hpp"
#include "sph/protocol/jsonrpc.hpp"
#include "sph/server/data_dir.hpp"
#include "sph/server/event_hub.hpp"
#include "sph/server/handlers.hpp"
#include "sph/server/local_executor.hpp"
#include "sph/server/scheduler.hpp"
#include "sph/server/store.hpp"

namespace sph::server {

struct Server::Impl {
  Impl(ServerConfig c, std::shared_ptr<spdlog::logger> l)
      : config(std::move(c)), log(std::move(l)), acceptor(io), signals(io) {}

  asio::awaitable<void> accept_loop();
  asio::awaitable<void> reject(tcp::socket socket);
  void begin_shutdown(const char* why);

  ServerConfig config;
  std::shared_ptr<spdlog::logger> log;
  std::optional<DataDir> dir;
  std::string token;
  std::optional<Store> store;
  EventHub hub;
  std::optional<LocalExecutor> executor;
  std::optional<Scheduler> scheduler;
  std::optional<Service> service;
  std::atomic<bool> stopping{false};
  std::atomic<std::size_t> connections{0};

  asio::io_context io{1};
  tcp::acceptor acceptor;
  asio::signal_set signals;
  std::optional<asio::executor_work_guard<asio::io_context::executor_type>> work;
  std::map<std::uint64_t, std::weak_ptr<Session>> sessions;  // io thread only
  std::uint64_t next_session = 1;
  std::thread stopper;
  // job.submit's validation; joined before the service and the store go.
  std::optional<asio::thread_pool> validators;
  std::uint16_t port = 0;
  bool started = false;
};

Server::Server(ServerConfig config, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(log))) {}

Server::~Server() {
  if (impl_->stopper.joinable()) impl_->stopper.join();
  if (impl_->validators) impl_->validators->join();
  if (impl_->scheduler) impl_->scheduler->stop();
}

void Server::start() {
  Impl& m = *impl_;
  ServerConfig& c = m.config;
  if (c.data_dir.empty()) c.data_dir = default_data_dir();
  m.dir.emplace(c.data_dir);
  m.token = m.dir->load_or_create_token(c.token_file);
  m.store.emplace(m.dir->database());

  const int total = c.threads > 0 ? c.threads : std::max(1, omp_get_num_procs());
  SchedulerOptions so;
  so.workers = std::max(1, c.workers);
  so.threads_per_job = std::max(1, total / so.workers);
  so.checkpoint_interval_s = c.checkpoint_interval_s;
  so.max_attempts = std::max(1, c.max_attempts);
  so.jobs_dir = m.dir->jobs();
  JobLimits limits;
  limits.max_memory_bytes = c.max_job_memory;
  limits.max_particles = static_cast<double>(c.max_particles);
  limits = resolve_limits(limits);
  LocalExecutorOptions eo;
  eo.worker = c.worker.empty() ? default_worker_path() : c.worker;
  eo.threads = so.threads_per_job;
  eo.checkpoint_interval_s = c.checkpoint_interval_s;
  eo.memory_limit_bytes = limits.max_memory_bytes;
  eo.time_limit_s = c.max_job_seconds;
  if (!std::filesystem::exists(eo.worker)) {
    throw std::runtime_error("no worker program " + eo.worker.string() + " (sph-worker)");
  }
  m.executor.emplace(eo, *m.log);
  m.scheduler.emplace(*m.store, m.hub, *m.executor, so, m.log);
  m.validators.emplace(2);
  m.service.emplace(Service{
      m.config, *m.store, m.hub, *m.scheduler, m.token, m.dir->jobs(),
      std::chrono::steady_clock::now(), [&m] { return m.connections.load(); }, m.stopping, *m.log,
      limits, [&m](std::function<void()> f) { asio::post(*m.validators, std::move(f)); }});

  const tcp::endpoint endpoint(asio::ip::make_address(c.host), c.port);
  m.acceptor.open(endpoint.protocol());
  m.acceptor.set_option(tcp::acceptor::reuse_address(true));
  m.acceptor.bind(endpoint);
  m.acceptor.listen(asio::socket_base::max_listen_connections);
  m.port = m.acceptor.local_endpoint().port();

  m.scheduler->start();
  m.work.emplace(m.io.get_executor());
  asio::co_spawn(m.io, m.accept_loop(), asio::detached);
  if (c.handle_signals) {
    m.signals.add(SIGTERM);
    m.signals.add(SIGINT);
    m.signals.async_wait([&m](const boost::system::error_code& ec, int signo) {
      if (!ec) m.begin_shutdown(signo == SIGTERM ? "SIGTERM" : "SIGINT");
    });
  }
  m.dir->write_endpoint(c.host, m.port);
  m.started = true;
  m.log->info(
      "sphd listening on {}:{}, data in {}, {} worker(s) x {} thread(s), checkpoints every {} s",
      c.host, m.port, c.data_dir.string(), so.workers, so.threads_per_job, c.checkpoint_interval_s);
  m.log->info("jobs run in {}, at most {:.3g} particles and {} MiB each, {} attempt(s)",
              eo.worker.string(), limits.max_particles, limits.max_memory_bytes >> 20,
              so.max_attempts);
}

asio::awaitable<void> Server::Impl::accept_loop() {
  while (acceptor.is_open()) {
    boost::system::error_code ec;
    tcp::socket socket =
        co_await acceptor.async_accept(asio::redirect_error(asio::use_awaitable, ec));
    if (ec) {
      if (!acceptor.is_open() || ec == asio::error::operation_aborted) break;
      // Out of file descriptors and the like: wait a moment rather than spin.
      log->warn("accept failed: {}", ec.message());
      asio::steady_timer pause(io, std::chrono::milliseconds(100));
      co_await pause.async_wait(asio::redirect_error(asio::use_awaitable, ec));
      continue;
    }
    if (sessions.size() >= config.max_connections || stopping.load()) {
      asio::co_spawn(io, reject(std::move(socket)), asio::detached);
      continue;
    }
    const std::uint64_t id = next_session++;
    auto session = std::make_shared<Session>(std::move(socket), id, *service, hub,
                                             [this](std::uint64_t closed) {
                                               sessions.erase(closed);
                                               connections = sessions.size();
                                             });
    sessions.emplace(id, session);
    connections = sessions.size();
    session->start();
  }
}

asio::awaitable<void> Server::Impl::reject(tcp::socket socket) {
  const std::string why =
      stopping.load()
          ? "the server is stopping"
          : fmt::format("the server has its maximum of {} connections", config.max_connections);
  log->warn("refused a connection: {}", why);
  const std::string line =
      protocol::encode(protocol::Response::failure(
          nullptr, {protocol::to_int(protocol::ErrorCode::kBusy), why, nullptr})) +
      "\n";
  boost::system::error_code ec;
  co_await asio::async_write(socket, asio::buffer(line),
                             asio::redirect_error(asio::use_awaitable, ec));
  socket.shutdown(tcp::socket::shutdown_both, ec);
  socket.close(ec);
}

void Server::Impl::begin_shutdown(const char* why) {
  if (stopping.exchange(true)) return;
  log->info("stopping ({}): no new connections; checkpointing running jobs", why);
  boost::system::error_code ec;
  acceptor.close(ec);
  signals.cancel(ec);
  scheduler->request_stop();
  // Suspending the jobs takes up to a time step each; the io thread keeps delivering their
  // last events meanwhile, then the connections are closed.
  stopper = std::thread([this] {
    scheduler->stop();
    asio::post(io, [this] {
      for (auto& [id, weak] : sessions) {
        if (auto s = weak.lock()) s->shut_down();
      }
      work.reset();
    });
  });
}

void Server::run() {
  Impl& m = *impl_;
  if (!m.started) throw std::logic_error("Server::run() before start()");
  m.io.run();
  if (m.stopper.joinable()) m.stopper.join();
  m.scheduler->stop();
  m.dir->remove_endpoint();
  m.log->info("sphd stopped");
  m.log->flush();
}

void Server::stop() {
  asio::post(impl_->io, [m = impl_.get()] { m->begin_shutdown("stop requested"); });
}

std::uint16_t Server::port() const {
  return impl_->port;
}
const std::string& Server::token() const {
  return impl_->token;
}
const std::filesystem::path& Server::data_dir() const {
  return impl_->config.data_dir;
}

std::shared_ptr<spdlog::logger> make_logger(const std::filesystem::path& log_file,
                                            const std::string& level) {
  std::vector<spdlog::sink_ptr> sinks;
  sinks.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  if (!log_file.empty()) {
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file.string()));
  }
  auto log = std::make_shared<spdlog::logger>("sphd", sinks.begin(), sinks.end());
  log->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  log->set_level(spdlog::level::from_str(level));
  log->flush_on(spdlog::level::info);
  return log;
}

}  // namespace sph::server
