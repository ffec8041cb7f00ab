// CURVE keys and authentication: key files, the allow list, and a server that
// lets in only the clients whose public key is on it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "common/net/curve_keys.h"
#include "common/net/sockets.h"

namespace fs = std::filesystem;
using namespace irvic::net;

namespace {

class CurveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("irvic_curve_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "allowed");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static void write(const std::string& p, const std::string& text) { std::ofstream(p) << text; }

  static std::string expect_error(const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error";
    return "";
  }

  // Sends `body` until the server receives something or the time is up.
  static bool delivered(ControlClient& client, ControlServer& server, const std::string& body, double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    Received msg;
    while (std::chrono::steady_clock::now() < deadline) {
      client.send(body);
      if (server.receive(50, msg)) return std::string(static_cast<const char*>(msg.data), msg.size) == body;
    }
    return false;
  }

  static bool eventually(const std::function<bool()>& ready, double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < deadline) {
      if (ready()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  // A CURVE server on a free loopback port that lets in the keys in allowed/.
  std::string start_server() {
    server_.require_curve({server_key_, path("allowed")});
    return server_.bind("tcp://127.0.0.1:*");
  }

  fs::path dir_;
  const CurveKeyPair server_key_ = generate_curve_key_pair();
  ControlServer server_{1 << 20};
};

}  // namespace

TEST_F(CurveTest, KeyFilesRoundTripAndKeepTheSecretPrivate) {
  const CurveKeyPair key = generate_curve_key_pair();
  EXPECT_TRUE(is_curve_key(key.public_key));
  EXPECT_TRUE(is_curve_key(key.secret_key));
  write_curve_key_files(key, path("learner"));

  const CurveKeyPair loaded = load_curve_key_pair(path("learner.key"));
  EXPECT_EQ(loaded.public_key, key.public_key);
  EXPECT_EQ(loaded.secret_key, key.secret_key);
  EXPECT_EQ(load_curve_public_key(path("learner.pub")), key.public_key);
  EXPECT_EQ(load_curve_public_key(path("learner.key")), key.public_key);
  EXPECT_EQ(curve_key_z85(curve_key_bytes(key.public_key)), key.public_key);

  struct stat st {};
  ASSERT_EQ(::stat(path("learner.key").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_NE(expect_error([&] { write_curve_key_files(generate_curve_key_pair(), path("learner")); }).find("exists"),
            std::string::npos);
  EXPECT_EQ(load_curve_public_key(path("learner.pub")), key.public_key) << "an existing key is never overwritten";
}

TEST_F(CurveTest, MalformedKeyFilesAreErrorsNamingTheFileAndWhatIsWrong) {
  const CurveKeyPair a = generate_curve_key_pair(), b = generate_curve_key_pair();
  write_curve_key_files(a, path("a"));
  EXPECT_NE(expect_error([&] { load_curve_key_pair(path("a.pub")); }).find("no secret-key"), std::string::npos);
  EXPECT_NE(expect_error([&] { load_curve_key_pair(path("missing.key")); }).find("irvic-keygen"), std::string::npos);

  write(path("short.key"), "secret-key = \"abc\"\n");
  EXPECT_NE(expect_error([&] { load_curve_key_pair(path("short.key")); }).find("short.key:1: secret-key"),
            std::string::npos);
  write(path("field.key"), "# comment\nsecret = \"" + a.secret_key + "\"\n");
  EXPECT_NE(expect_error([&] { load_curve_key_pair(path("field.key")); }).find("field.key:2: unknown field 'secret'"),
            std::string::npos);
  write(path("mixed.key"), "public-key = \"" + b.public_key + "\"\nsecret-key = \"" + a.secret_key + "\"\n");
  EXPECT_NE(expect_error([&] { load_curve_key_pair(path("mixed.key")); }).find("not the public key"),
            std::string::npos);
  EXPECT_NE(expect_error([&] { client_curve_from_files(path("a.key"), ""); }).find("go together"), std::string::npos);
  EXPECT_FALSE(client_curve_from_files("", "").has_value());
}

TEST_F(CurveTest, AllowListReadsEveryPubFileOfAFolderOrTheKeysOfOneFile) {
  const CurveKeyPair a = generate_curve_key_pair(), b = generate_curve_key_pair(), c = generate_curve_key_pair();
  write_curve_key_files(a, path("allowed/a"));  // a.key beside it is not read
  write_curve_key_files(b, path("allowed/b"));
  EXPECT_EQ(load_curve_allow_list(path("allowed")), (std::vector<std::string>{a.public_key, b.public_key}));
  write(path("list.txt"), "# two actor hosts\n" + a.public_key + "\npublic-key = \"" + c.public_key + "\"\n");
  EXPECT_EQ(load_curve_allow_list(path("list.txt")), (std::vector<std::string>{c.public_key, a.public_key}));
  EXPECT_NE(expect_error([&] { load_curve_allow_list(path("nowhere")); }).find("does not exist"), std::string::npos);

  // '=' is a Z85 digit: a bare key holding one is a key, not a field.
  CurveKeyPair with_equals = generate_curve_key_pair();
  for (int i = 0; i < 1000 && with_equals.public_key.find('=') == std::string::npos; ++i) {
    with_equals = generate_curve_key_pair();
  }
  ASSERT_NE(with_equals.public_key.find('='), std::string::npos);
  write(path("equals.txt"), with_equals.public_key + "\n");
  EXPECT_EQ(load_curve_allow_list(path("equals.txt")), std::vector<std::string>{with_equals.public_key});
}

TEST_F(CurveTest, ServerLetsInOnlyAllowedKeysAndCountsWhatItRefuses) {
  const CurveKeyPair actor = generate_curve_key_pair(), stranger = generate_curve_key_pair(),
                     impostor = generate_curve_key_pair();
  write_curve_key_files(actor, path("allowed/actor"));
  const std::string endpoint = start_server();
  ControlServer& server = server_;
  const CurveKeyPair& server_key = server_key_;

  ClientCurve allowed{actor, server_key.public_key};
  ControlClient good;
  good.connect(endpoint, &allowed);
  ASSERT_TRUE(delivered(good, server, "hello", 10));
  EXPECT_EQ(good.handshake_failure(), "");

  ClientCurve unknown{stranger, server_key.public_key};
  ControlClient refused;
  refused.connect(endpoint, &unknown);
  EXPECT_FALSE(delivered(refused, server, "let me in", 1.5));
  EXPECT_TRUE(eventually([&] { return refused.handshake_failure().find("refused") != std::string::npos; }, 5))
      << refused.handshake_failure();
  EXPECT_GE(server.refused().unauthorized_key, 1u);

  ControlClient plain;
  plain.connect(endpoint);
  EXPECT_FALSE(delivered(plain, server, "no keys", 1.5));
  // The mismatch, or the hang-up before its reason arrived: both name CURVE.
  EXPECT_TRUE(eventually([&] { return plain.handshake_failure().find("CURVE") != std::string::npos; }, 5))
      << plain.handshake_failure();

  ClientCurve wrong_server{actor, impostor.public_key};
  ControlClient misled;
  misled.connect(endpoint, &wrong_server);
  EXPECT_FALSE(delivered(misled, server, "wrong server key", 1.5));
  EXPECT_TRUE(eventually([&] { return misled.handshake_failure().find("--learner-key") != std::string::npos; }, 5))
      << misled.handshake_failure();
  EXPECT_TRUE(eventually([&] { return server.refused().failed_handshake >= 2; }, 5))
      << "the plain and the misled client: " << server.refused().failed_handshake;

  EXPECT_TRUE(delivered(good, server, "still here", 5)) << "refused peers do not disturb admitted ones";
}

// A refused client does not retry by itself (ZeroMQ treats 400 as final), but
// its next connection is checked against the list as it is on disk then.
TEST_F(CurveTest, AKeyAddedToTheAllowListGetsInWithoutRestartingTheServer) {
  const CurveKeyPair late = generate_curve_key_pair();
  const std::string endpoint = start_server();
  ControlServer& server = server_;
  ClientCurve curve{late, server_key_.public_key};
  ControlClient client;
  client.connect(endpoint, &curve);
  EXPECT_FALSE(delivered(client, server, "early", 1.0));
  write_curve_key_files(late, path("allowed/late"));
  EXPECT_TRUE(eventually(
      [&] {
        client.connect(endpoint, &curve);
        return delivered(client, server, "now", 0.5);
      },
      10));
}

TEST_F(CurveTest, AKeyRemovedFromTheAllowListIsRefusedAtItsNextConnection) {
  const CurveKeyPair revoked = generate_curve_key_pair();
  write_curve_key_files(revoked, path("allowed/revoked"));
  const std::string endpoint = start_server();
  ControlServer& server = server_;
  ClientCurve curve{revoked, server_key_.public_key};
  ControlClient client;
  client.connect(endpoint, &curve);
  ASSERT_TRUE(delivered(client, server, "before", 10));
  fs::remove(path("allowed/revoked.pub"));
  // The list is read again at most once a second: reconnects in that second
  // may still get in. Bounded by time, not by a count: 20 reconnects once
  // all fitted in that second.
  bool refused = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!refused && std::chrono::steady_clock::now() < deadline) {
    client.connect(endpoint, &curve);
    if (delivered(client, server, "after", 0.5)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    refused = eventually([&] { return client.handshake_failure().find("refused") != std::string::npos; }, 2);
  }
  EXPECT_TRUE(refused) << client.handshake_failure();
  EXPECT_GE(server.refused().unauthorized_key, 1u);
}

TEST_F(CurveTest, CurveOnInprocIsAnErrorNotASilentNoOp) {
  server_.require_curve({server_key_, path("allowed")});
  EXPECT_NE(expect_error([&] { server_.bind("inproc://curve-test"); }).find("inproc"), std::string::npos);
}
