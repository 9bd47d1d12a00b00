// The client library against a real sphd: calls that outlive their connection, and an event
// stream that resumes across a daemon restart with no gap and no duplicate.
#include <gtest/gtest.h>
#include <signal.h>

#include <variant>

#include "processes.hpp"
#include "service_fixtures.hpp"
#include "sph/client/client.hpp"
#include "sph/client/errors.hpp"
#include "sph/client/subscription.hpp"

namespace sph::test {
namespace {

client::ClientOptions options_for(const Sphd& sphd) {
  client::ClientOptions o;
  o.target.address = client::Endpoint{"127.0.0.1", sphd.port()};
  o.target.token = sphd.token();
  o.timeouts.call = client::Seconds(30);
  return o;
}

TEST(ClientLibrary, CallsAndTheirErrors) {
  TempDir dir;
  Sphd sphd(dir.path() / "data");
  client::Client c(options_for(sphd));
  EXPECT_EQ(c.connect().server, "sphd");
  protocol::SubmitParams p;
  p.case_json = small_case();
  const auto r = c.submit(p);
  EXPECT_TRUE(r.created);
  EXPECT_EQ(c.job(r.job_id).name, "taylor_green");
  EXPECT_EQ(c.jobs().size(), 1u);
  try {
    c.job("job-42");
    FAIL() << "no such job";
  } catch (const client::RemoteError& e) {
    EXPECT_TRUE(e.is(protocol::ErrorCode::kJobNotFound));
  }
  auto wrong = options_for(sphd);
  wrong.target.token = "wrong";
  client::Client w(wrong);
  try {
    w.jobs();
    FAIL() << "a wrong token";
  } catch (const client::RemoteError& e) {
    EXPECT_TRUE(e.is(protocol::ErrorCode::kUnauthorized));
  }
  const auto port = sphd.port();
  ASSERT_EQ(sphd.stop(), 0);
  client::ClientOptions gone = options_for(sphd);
  gone.target.address = client::Endpoint{"127.0.0.1", port};
  EXPECT_THROW(client::Client(gone).jobs(), client::ConnectionError);
}

TEST(ClientLibrary, ACallReconnectsWhenTheServerClosedItsConnection) {
  TempDir dir;
  auto sphd = std::make_unique<Sphd>(dir.path() / "data");
  const auto port = sphd->port();
  client::Client c(options_for(*sphd));
  const double first = c.server_status().uptime_s;
  ASSERT_EQ(sphd->stop(), 0);
  sphd = std::make_unique<Sphd>(dir.path() / "data", std::vector<std::string>{}, port);
  const auto again = c.server_status();
  EXPECT_LT(again.uptime_s, first + 30.0);
  EXPECT_EQ(again.connections, 1) << "one new connection, the old one is gone";
}

TEST(ClientLibrary, ASubscriptionResumesAcrossARestartWithoutGapOrDuplicate) {
  TempDir dir;
  const std::vector<std::string> args = {"--checkpoint-interval", "0.5"};
  auto sphd = std::make_unique<Sphd>(dir.path() / "data", args);
  const auto port = sphd->port();
  const auto options = options_for(*sphd);
  client::Client c(options);
  protocol::SubmitParams p;
  p.case_json = endless_case();
  const std::string job = c.submit(p).job_id;

  std::vector<std::int64_t> seqs;
  std::vector<double> sample_t;
  int changes = 0;
  client::ReconnectPolicy policy;
  policy.on_connection_change = [&](const std::string&) { ++changes; };
  client::Subscription events(options, job, 0, policy);
  const auto read_until = [&](const std::function<bool(const protocol::JobEvent&)>& done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
    while (std::chrono::steady_clock::now() < deadline) {
      auto e = events.next(client::Seconds(1));
      if (!e) continue;
      seqs.push_back(e->event.seq);
      if (std::holds_alternative<protocol::SampleEvent>(e->event.body)) {
        sample_t.push_back(e->event.t);
      }
      if (done(e->event)) return true;
    }
    return false;
  };
  std::size_t samples = 0;
  ASSERT_TRUE(read_until([&](const protocol::JobEvent& e) {
    return std::holds_alternative<protocol::SampleEvent>(e.body) && ++samples >= 4;
  }));
  ASSERT_EQ(sphd->stop(), 0);
  sphd = std::make_unique<Sphd>(dir.path() / "data", args, port);
  samples = 0;
  ASSERT_TRUE(read_until([&](const protocol::JobEvent& e) {
    return std::holds_alternative<protocol::SampleEvent>(e.body) && ++samples >= 4;
  }));
  EXPECT_EQ(events.reconnections(), 1);
  EXPECT_EQ(changes, 2) << "told of the loss and of the return";
  client::Client(options).cancel(job);
  ASSERT_TRUE(read_until([](const protocol::JobEvent& e) {
    const auto* s = std::get_if<protocol::StateEvent>(&e.body);
    return s != nullptr && protocol::is_final(s->state);
  }));
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    ASSERT_EQ(seqs[i], static_cast<std::int64_t>(i + 1)) << "no gap, no duplicate";
  }
  for (std::size_t i = 1; i < sample_t.size(); ++i) EXPECT_GT(sample_t[i], sample_t[i - 1]);
  EXPECT_EQ(events.last_seq(), seqs.back());
}

TEST(ClientLibrary, ASilentServerIsProbedAndTheStreamResumesWhenItAnswersAgain) {
  TempDir dir;
  Sphd sphd(dir.path() / "data");
  auto options = options_for(sphd);
  options.timeouts.call = client::Seconds(0.5);
  options.timeouts.connect = client::Seconds(0.5);
  client::Client c(options);
  protocol::SubmitParams p;
  p.case_json = endless_case();
  const std::string blocker = c.submit(p).job_id;
  p.case_json = small_case();
  const std::string job = c.submit(p).job_id;  // queued behind the endless one: silent

  std::vector<std::string> changes;
  client::ReconnectPolicy policy;
  policy.probe_after = client::Seconds(0.3);
  policy.on_connection_change = [&](const std::string& why) { changes.push_back(why); };
  client::Subscription events(options, job, 0, policy);
  auto first = events.next(client::Seconds(30));
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->event.seq, 1);
  sphd.signal(SIGSTOP);  // the connection stays up, nothing answers
  const bool noticed = [&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (changes.empty() && std::chrono::steady_clock::now() < deadline) {
      EXPECT_FALSE(events.next(client::Seconds(0.2)).has_value());
    }
    return !changes.empty();
  }();
  sphd.signal(SIGCONT);
  ASSERT_TRUE(noticed) << "the silent server was not probed";
  EXPECT_NE(changes[0].find("job.get"), std::string::npos) << changes[0];
  client::Client(options_for(sphd)).cancel(blocker);
  std::vector<std::int64_t> seqs = {first->event.seq};
  for (;;) {
    auto e = events.next(client::Seconds(60));
    ASSERT_TRUE(e.has_value()) << "the stream did not go on";
    seqs.push_back(e->event.seq);
    const auto* s = std::get_if<protocol::StateEvent>(&e->event.body);
    if (s != nullptr && protocol::is_final(s->state)) {
      EXPECT_EQ(s->state, protocol::JobState::kSucceeded);
      break;
    }
  }
  for (std::size_t i = 0; i < seqs.size(); ++i)
    EXPECT_EQ(seqs[i], static_cast<std::int64_t>(i + 1));
  EXPECT_GE(events.reconnections(), 1);
  EXPECT_TRUE(changes.back().empty()) << "told that it is back";
}

TEST(ClientLibrary, ASubscriptionGivesUpWhenTheServerStaysAway) {
  TempDir dir;
  auto sphd = std::make_unique<Sphd>(dir.path() / "data");
  const auto options = options_for(*sphd);
  protocol::SubmitParams p;
  p.case_json = small_case();
  const std::string job = client::Client(options).submit(p).job_id;
  client::ReconnectPolicy policy;
  policy.give_up_after = client::Seconds(1.0);
  client::Subscription events(options, job, 0, policy);
  ASSERT_TRUE(events.next(client::Seconds(30)).has_value());
  ASSERT_EQ(sphd->stop(), 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(
      {
        for (;;) events.next(client::Seconds(30));
      },
      client::ConnectionError);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

TEST(ClientLibrary, ASubscriptionEndsWithStateDeletedWhenItsJobIsDeleted) {
  TempDir dir;
  Sphd sphd(dir.path() / "data");
  client::Client c(options_for(sphd));
  protocol::SubmitParams p;
  p.case_json = small_case();
  const std::string job = c.submit(p).job_id;
  client::Subscription events(options_for(sphd), job);
  std::optional<protocol::JobState> last;
  while (!last || !protocol::is_final(*last)) {
    auto e = events.next(client::Seconds(60));
    ASSERT_TRUE(e) << "no event within 60 s";
    if (const auto* st = std::get_if<protocol::StateEvent>(&e->event.body)) last = st->state;
  }
  EXPECT_EQ(last, protocol::JobState::kSucceeded);
  c.remove(job);
  auto e = events.next(client::Seconds(10));
  ASSERT_TRUE(e);
  const auto* st = std::get_if<protocol::StateEvent>(&e->event.body);
  ASSERT_NE(st, nullptr);
  EXPECT_EQ(st->state, protocol::JobState::kDeleted);
  EXPECT_EQ(e->event.job_id, job);
}

}  // namespace
}  // namespace sph::test
