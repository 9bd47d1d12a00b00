#include "sph/server/server.hpp"

#include <omp.h>
#include <unistd.h>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <atomic>
#include <csignal>
#include <future>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "asio.hpp"
#include "http_server.hpp"
#include "session.hpp"
#include "sph/protocol/jsonrpc.hpp"
#include "sph/server/command.hpp"
#include "sph/server/data_dir.hpp"
#include "sph/server/event_hub.hpp"
#include "sph/server/handlers.hpp"
#include "sph/server/local_executor.hpp"
#include "sph/server/metrics.hpp"
#include "sph/server/scheduler.hpp"
#include "sph/server/slurm_executor.hpp"
#include "sph/server/store.hpp"
#include "sph/server/tls.hpp"
#include "stream.hpp"

namespace sph::server {

struct Server::Impl {
  Impl(ServerConfig c, std::shared_ptr<spdlog::logger> l)
      : config(std::move(c)), log(std::move(l)), acceptor(io), signals(io) {}

  asio::awaitable<void> accept_loop();
  asio::awaitable<void> reject(tcp::socket socket);
  asio::awaitable<void> sample_loop();
  // Makes room for a new connection from `address`; false when every slot is authenticated.
  bool make_room(const std::string& address);
  protocol::ServerMetrics::Connections connection_states();
  void setup_tls();
  void begin_shutdown(const char* why);

  ServerConfig config;
  std::shared_ptr<spdlog::logger> log;
  std::optional<DataDir> dir;
  std::string token;
  std::optional<Store> store;
  EventHub hub;
  std::unique_ptr<Executor> executor;
  std::optional<Scheduler> scheduler;
  std::optional<Service> service;
  std::atomic<bool> stopping{false};
  std::atomic<std::size_t> connections{0};
  Metrics metrics;
  std::optional<ssl::context> tls;  // set when the listener speaks TLS

  asio::io_context io{1};
  tcp::acceptor acceptor;
  asio::signal_set signals;
  std::optional<HttpServer> http;  // the dashboard, with --http
  asio::steady_timer sampler{io};  // samples the event count for server.metrics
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

  const bool slurm = c.executor == "slurm";
  if (!slurm && c.executor != "local") {
    throw std::runtime_error("unknown executor " + c.executor + " (local or slurm)");
  }
  const int total = c.threads > 0 ? c.threads : std::max(1, omp_get_num_procs());
  SchedulerOptions so;
  // Under Slurm a worker thread only follows its batch job: as many as may be in Slurm at once,
  // each with --threads CPUs (1 unless given).
  so.workers = slurm ? std::max(1, c.slurm_jobs) : std::max(1, c.workers);
  so.threads_per_job = slurm ? std::max(1, c.threads) : std::max(1, total / so.workers);
  so.checkpoint_interval_s = c.checkpoint_interval_s;
  so.max_attempts = std::max(1, c.max_attempts);
  so.jobs_dir = m.dir->jobs();
  JobLimits limits;
  limits.max_memory_bytes = c.max_job_memory;
  limits.max_particles = static_cast<double>(c.max_particles);
  limits = resolve_limits(limits);
  const auto worker = c.worker.empty() ? default_worker_path() : c.worker;
  if (!std::filesystem::exists(worker)) {
    throw std::runtime_error("no worker program " + worker.string() + " (sph-worker)");
  }
  if (slurm) {
    SlurmExecutorOptions eo;
    eo.worker = worker;
    eo.cpus = so.threads_per_job;
    eo.checkpoint_interval_s = c.checkpoint_interval_s;
    eo.time_limit_s = c.max_job_seconds;
    eo.partition = c.slurm_partition;
    eo.account = c.slurm_account;
    std::istringstream extra(c.slurm_extra);
    for (std::string word; extra >> word;) eo.extra.push_back(word);
    const auto probe = run_command({"squeue", "-h", "-u", std::to_string(::getuid()), "-o", "%i"});
    if (!probe.ok()) {
      throw std::runtime_error("--executor slurm: squeue does not answer: " + probe.message());
    }
    m.executor = std::make_unique<SlurmExecutor>(eo, *m.log);
  } else {
    LocalExecutorOptions eo;
    eo.worker = worker;
    eo.threads = so.threads_per_job;
    eo.checkpoint_interval_s = c.checkpoint_interval_s;
    eo.memory_limit_bytes = limits.max_memory_bytes;
    eo.time_limit_s = c.max_job_seconds;
    m.executor = std::make_unique<LocalExecutor>(eo, *m.log);
  }
  m.scheduler.emplace(*m.store, m.hub, *m.executor, so, m.log);
  m.validators.emplace(2);
  m.service.emplace(
      Service{m.config, *m.store, m.hub, *m.scheduler, m.token, m.dir->jobs(),
              std::chrono::steady_clock::now(), [&m] { return m.connections.load(); }, m.stopping,
              *m.log, m.metrics, [&m] { return m.connection_states(); }, limits,
              [&m](std::function<void()> f) { asio::post(*m.validators, std::move(f)); }});
  m.setup_tls();

  const tcp::endpoint endpoint(asio::ip::make_address(c.host), c.port);
  m.acceptor.open(endpoint.protocol());
  m.acceptor.set_option(tcp::acceptor::reuse_address(true));
  m.acceptor.bind(endpoint);
  m.acceptor.listen(asio::socket_base::max_listen_connections);
  m.port = m.acceptor.local_endpoint().port();
  if (c.http) {
    m.http.emplace(m.io, *m.service, *c.http);
    m.http->start();
  }

  m.scheduler->start();
  m.work.emplace(m.io.get_executor());
  asio::co_spawn(m.io, m.accept_loop(), asio::detached);
  asio::co_spawn(m.io, m.sample_loop(), asio::detached);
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
      "sphd listening on {}:{}{}, data in {}, {} worker(s) x {} thread(s), checkpoints every {} s",
      c.host, m.port, m.tls ? " (TLS)" : "", c.data_dir.string(), so.workers, so.threads_per_job,
      c.checkpoint_interval_s);
  m.log->info("jobs run in {}{}, at most {:.3g} particles and {} MiB each, {} attempt(s)",
              worker.string(), slurm ? " as Slurm batch jobs" : "", limits.max_particles,
              limits.max_memory_bytes >> 20, so.max_attempts);
}

void Server::Impl::setup_tls() {
  const auto fingerprint_file = dir->root() / "tls-fingerprint";
  const bool loopback = is_loopback_host(config.host);
  // A certificate given is TLS asked for.
  if (!config.tls && config.tls_cert.empty() && (loopback || config.insecure_listen)) {
    // Clients of the local daemon look for this file to know that it speaks TLS.
    std::error_code ec;
    std::filesystem::remove(fingerprint_file, ec);
    if (!loopback) {
      log->warn(
          "listening on {} without TLS (--insecure-listen): the token crosses the network "
          "in clear",
          config.host);
    }
    return;
  }
  if (config.tls_cert.empty() != config.tls_key.empty()) {
    throw std::runtime_error("--tls-cert and --tls-key go together");
  }
  auto cert = config.tls_cert, key = config.tls_key;
  if (cert.empty()) {
    cert = dir->root() / "tls-cert.pem";
    key = dir->root() / "tls-key.pem";
    std::error_code ec;
    if (!std::filesystem::exists(cert, ec) || !std::filesystem::exists(key, ec)) {
      write_self_signed_certificate(cert, key, asio::ip::host_name());
      log->info("made a self-signed TLS certificate: {}", cert.string());
    }
  }
  tls.emplace(ssl::context::tls_server);
  tls->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                   ssl::context::no_sslv3 | ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 |
                   ssl::context::single_dh_use);
  try {
    tls->use_certificate_chain_file(cert.string());
    tls->use_private_key_file(key.string(), ssl::context::pem);
  } catch (const std::exception& e) {
    throw std::runtime_error("TLS: cannot load " + cert.string() + " and " + key.string() + ": " +
                             e.what());
  }
  const std::string fingerprint = certificate_fingerprint(cert);
  write_file_atomically(fingerprint_file, fingerprint + "\n", 0644);
  log->info("TLS on; certificate SHA-256 fingerprint {}", fingerprint);
}

bool Server::Impl::make_room(const std::string& address) {
  std::shared_ptr<Session> oldest, oldest_here;
  std::size_t pending = 0, pending_here = 0, open = 0;
  for (const auto& [id, weak] : sessions) {  // in id order: oldest first
    const auto s = weak.lock();
    if (!s || s->closing()) continue;
    ++open;
    if (s->authenticated()) continue;
    ++pending;
    if (!oldest) oldest = s;
    if (s->address() == address) {
      ++pending_here;
      if (!oldest_here) oldest_here = s;
    }
  }
  const auto evict = [this](const std::shared_ptr<Session>& s, const std::string& why) {
    ++metrics.evicted;
    s->evict(why + "; the oldest connection without hello makes room");
  };
  if (oldest_here && pending_here >= config.max_unauthenticated_per_address) {
    evict(oldest_here,
          fmt::format("{} connections without hello from {}", pending_here + 1, address));
    return true;
  }
  if (oldest && pending >= config.max_unauthenticated) {
    evict(oldest, fmt::format("{} connections without hello", pending + 1));
    return true;
  }
  if (open < config.max_connections) return true;
  if (!oldest) return false;
  evict(oldest,
        fmt::format("the server has its maximum of {} connections", config.max_connections));
  return true;
}

protocol::ServerMetrics::Connections Server::Impl::connection_states() {
  // The session table belongs to the io thread; a handler run elsewhere asks it there.
  if (!io.get_executor().running_in_this_thread()) {
    auto answer = std::make_shared<std::promise<protocol::ServerMetrics::Connections>>();
    auto result = answer->get_future();
    asio::post(io, [this, answer] { answer->set_value(connection_states()); });
    // The io thread is gone only while stopping: then no counts rather than a hang.
    if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready) return {};
    return result.get();
  }
  protocol::ServerMetrics::Connections c;
  for (const auto& [id, weak] : sessions) {
    const auto s = weak.lock();
    if (!s || s->closing()) continue;
    if (!s->authenticated()) {
      ++c.unauthenticated;
    } else if (s->subscribed()) {
      ++c.subscribed;
    } else {
      ++c.authenticated;
    }
  }
  return c;
}

asio::awaitable<void> Server::Impl::sample_loop() {
  while (!stopping.load()) {
    metrics.sample_events(hub.published(), std::chrono::steady_clock::now());
    sampler.expires_after(std::chrono::seconds(1));
    boost::system::error_code ec;
    co_await sampler.async_wait(asio::redirect_error(asio::use_awaitable, ec));
  }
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
    ++metrics.accepted;
    boost::system::error_code peer_ec;
    const auto peer = socket.remote_endpoint(peer_ec);
    const std::string address = peer_ec ? "?" : peer.address().to_string();
    // Evicted sessions linger for a moment (their busy reply is flushed) but hold no slot, so
    // the hard ceiling on sockets is twice the cap.
    if (stopping.load() || sessions.size() >= 2 * config.max_connections || !make_room(address)) {
      ++metrics.refused;
      asio::co_spawn(io, reject(std::move(socket)), asio::detached);
      continue;
    }
    const std::uint64_t id = next_session++;
    Stream stream = tls ? Stream(std::move(socket), *tls) : Stream(std::move(socket));
    auto session = std::make_shared<Session>(std::move(stream), id, *service, hub, metrics,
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
  sampler.cancel();
  scheduler->request_stop();
  // Suspending the jobs takes up to a time step each; the io thread keeps delivering their
  // last events meanwhile, then the connections are closed.
  stopper = std::thread([this] {
    scheduler->stop();
    asio::post(io, [this] {
      if (http) http->stop();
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
