// TLS between the client and sphd, over loopback with `sphd --tls` (CI cannot listen off
// loopback; there TLS is the default): the right fingerprint connects, a wrong one is refused,
// the certificate verifies as a CA bundle, the local daemon's fingerprint is found in its
// folder, plaintext to the TLS port gets no JSON-RPC answer, and sphctl does the same.
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "processes.hpp"
#include "service_fixtures.hpp"
#include "sph/client/client.hpp"
#include "sph/client/errors.hpp"
#include "sph/client/tcp_socket.hpp"

namespace sph::test {
namespace {

std::string fingerprint_of(const Sphd& sphd) {
  return client::read_first_line(sphd.data() / "tls-fingerprint");
}

client::ClientOptions tls_options_for(const Sphd& sphd) {
  client::ClientOptions o;
  o.target.address = client::Endpoint{"127.0.0.1", sphd.port()};
  o.target.token = sphd.token();
  o.target.tls = true;
  return o;
}

TEST(Tls, TheRightFingerprintConnectsAndAWrongOneIsRefused) {
  TempDir dir;
  Sphd sphd(dir.path() / "data", {"--tls"});
  const std::string pin = fingerprint_of(sphd);
  EXPECT_EQ(client::normalize_fingerprint(pin), pin);

  auto right = tls_options_for(sphd);
  right.target.fingerprint = pin;
  client::Client c(right);
  EXPECT_EQ(c.connect().server, "sphd");
  EXPECT_EQ(c.server_status().server, "sphd");

  auto wrong = tls_options_for(sphd);
  wrong.target.fingerprint = std::string(64, '0');
  try {
    client::Client(wrong).connect();
    FAIL() << "a certificate that is not the pinned one was accepted";
  } catch (const client::ConnectionError& e) {
    EXPECT_NE(std::string(e.what()).find(pin), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("refusing"), std::string::npos) << e.what();
  }

  // Without a pin, the system's CAs do not know a self-signed certificate.
  EXPECT_THROW(client::Client(tls_options_for(sphd)).connect(), client::ConnectionError);
}

TEST(Tls, TheCertificateVerifiesAsACaBundleAndTheLocalFingerprintIsFound) {
  TempDir dir;
  Sphd sphd(dir.path() / "data", {"--tls"});
  auto by_ca = tls_options_for(sphd);
  by_ca.target.ca_file = sphd.data() / "tls-cert.pem";
  EXPECT_EQ(client::Client(by_ca).connect().server, "sphd");

  // The local daemon, found through its endpoint file: TLS because its folder holds
  // tls-fingerprint, and pinned to it.
  client::ClientOptions local;
  local.target.address = sphd.data() / "endpoint";
  local.target.token = sphd.token();
  const auto o = local.target.tls_options(local.target.endpoint());
  EXPECT_TRUE(o.enabled);
  EXPECT_EQ(o.fingerprint, fingerprint_of(sphd));
  EXPECT_EQ(client::Client(local).server_status().server, "sphd");

  // An explicit address falls back to the local daemon's fingerprint.
  client::Environment env;
  env.xdg_data_home = dir.path().string();
  std::filesystem::rename(sphd.data() / "tls-fingerprint", dir.path() / "fp");
  std::filesystem::create_directories(dir.path() / "sph");
  std::filesystem::copy_file(dir.path() / "fp", dir.path() / "sph" / "tls-fingerprint");
  client::TlsFlags flags;
  flags.force = true;
  auto t = client::resolve_target(sphd.endpoint(), sphd.token(), env, std::nullopt, flags);
  EXPECT_EQ(t.tls_options(t.endpoint()).fingerprint, client::read_first_line(dir.path() / "fp"));
  client::ClientOptions explicit_target;
  explicit_target.target = t;
  EXPECT_EQ(client::Client(explicit_target).server_status().server, "sphd");
}

TEST(Tls, AGivenCertificateIsServedAndKeepsItsFingerprintAcrossRestarts) {
  TempDir dir;
  std::string pin;
  {
    Sphd first(dir.path() / "first", {"--tls"});
    pin = fingerprint_of(first);
  }
  {
    Sphd again(dir.path() / "first", {"--tls"});
    EXPECT_EQ(fingerprint_of(again), pin) << "the self-signed certificate is made once";
  }
  // --tls-cert turns TLS on by itself, also on loopback.
  const auto cert = (dir.path() / "first" / "tls-cert.pem").string();
  const auto key = (dir.path() / "first" / "tls-key.pem").string();
  Sphd other(dir.path() / "other", {"--tls-cert", cert, "--tls-key", key});
  EXPECT_EQ(fingerprint_of(other), pin);
  EXPECT_FALSE(std::filesystem::exists(other.data() / "tls-cert.pem"));
  auto o = tls_options_for(other);
  o.target.fingerprint = pin;
  EXPECT_EQ(client::Client(o).server_status().server, "sphd");
}

// sphd on every interface (reached here through 127.0.0.1); nullopt where this machine does
// not let a test bind 0.0.0.0.
std::optional<std::uint16_t> start_on_every_interface(std::optional<ChildProcess>& process,
                                                      const std::filesystem::path& data,
                                                      std::vector<std::string> extra) {
  std::filesystem::create_directories(data);
  std::vector<std::string> argv = {SPHD_PATH,     "--listen",  "0.0.0.0:0", "--data",
                                   data.string(), "--threads", "1"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  process.emplace(argv, std::map<std::string, std::string>{}, data / "sphd.out", data / "sphd.err");
  std::string text;
  const bool up = eventually(
      [&] {
        std::ifstream in(data / "endpoint");
        return in && std::getline(in, text) && !text.empty();
      },
      Seconds(30));
  if (!up) return std::nullopt;
  return static_cast<std::uint16_t>(std::stoi(text.substr(text.rfind(':') + 1)));
}

TEST(Tls, AListenerOffLoopbackSpeaksTlsUnlessInsecureListenIsGiven) {
  TempDir dir;
  std::optional<ChildProcess> tls_sphd, plain_sphd;
  const auto tls_port = start_on_every_interface(tls_sphd, dir.path() / "tls", {});
  if (!tls_port) GTEST_SKIP() << "cannot listen on 0.0.0.0 here: " << tls_sphd->err();
  const auto token = client::read_first_line(dir.path() / "tls" / "token");
  client::ClientOptions o;
  o.target.address = client::Endpoint{"127.0.0.1", *tls_port};
  o.target.token = token;
  EXPECT_THROW(client::Client(o).connect(), client::ClientError) << "plaintext to TLS";
  o.target.tls = true;
  o.target.fingerprint = client::read_first_line(dir.path() / "tls" / "tls-fingerprint");
  EXPECT_EQ(client::Client(o).server_status().server, "sphd");

  const auto plain_port =
      start_on_every_interface(plain_sphd, dir.path() / "plain", {"--insecure-listen"});
  ASSERT_TRUE(plain_port) << plain_sphd->err();
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "plain" / "tls-fingerprint"));
  client::ClientOptions p;
  p.target.address = client::Endpoint{"127.0.0.1", *plain_port};
  p.target.token = client::read_first_line(dir.path() / "plain" / "token");
  EXPECT_EQ(client::Client(p).server_status().server, "sphd");
  EXPECT_NE(read_file(dir.path() / "plain" / "sphd.log").find("--insecure-listen"),
            std::string::npos);
  tls_sphd->signal(SIGTERM);
  plain_sphd->signal(SIGTERM);
  EXPECT_EQ(tls_sphd->wait(Seconds(30)), 0);
  EXPECT_EQ(plain_sphd->wait(Seconds(30)), 0);
}

TEST(Tls, PlaintextToATlsPortGetsNoJsonRpcAnswer) {
  TempDir dir;
  Sphd sphd(dir.path() / "data", {"--tls"});
  auto plain =
      client::TcpSocket::connect(client::Endpoint{"127.0.0.1", sphd.port()}, client::Seconds(5));
  EXPECT_FALSE(plain.is_tls());
  plain.send_all(nlohmann::json{{"jsonrpc", "2.0"},
                                {"id", 1},
                                {"method", "hello"},
                                {"params", {{"token", sphd.token()}, {"protocol", 1}}}}
                         .dump() +
                     "\n",
                 client::Clock::now() + std::chrono::seconds(5));
  std::string got;
  const auto deadline = client::Clock::now() + std::chrono::seconds(5);
  try {
    while (client::Clock::now() < deadline) {
      auto bytes = plain.receive_some(deadline);
      if (!bytes || bytes->empty()) break;
      got += *bytes;
    }
  } catch (const client::ConnectionError&) {
    // reset by the server: no answer either
  }
  EXPECT_EQ(got.find("\"result\""), std::string::npos) << got;
  EXPECT_EQ(got.find("jsonrpc"), std::string::npos) << got;
}

TEST(Tls, SphctlPinsTheFingerprint) {
  TempDir dir;
  Sphd sphd(dir.path() / "data", {"--tls"});
  const std::string pin = fingerprint_of(sphd);
  const auto ok = sphctl({"--json", "--tls", "--tls-fingerprint", pin, "server"}, env_of(sphd));
  EXPECT_EQ(ok.rc, 0) << ok.err;
  EXPECT_NE(ok.out.find("sphd"), std::string::npos) << ok.out;
  auto env = env_of(sphd);
  env["SPH_TLS_FINGERPRINT"] = std::string(64, 'a');
  const auto refused = sphctl({"--tls", "server"}, env);
  EXPECT_EQ(refused.rc, 3) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("fingerprint"), std::string::npos) << refused.err;
  const auto malformed = sphctl({"--tls-fingerprint", "xyz", "server"}, env_of(sphd));
  EXPECT_NE(malformed.rc, 0);
}

}  // namespace
}  // namespace sph::test
