#include <gtest/gtest.h>
#include <jig/core/cli.h>
#include <jig/dds/security.h>
#include <stdlib.h>
#include <support/expect_throw_message.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace jig::dds {
namespace {

// Two deployments made by scripts/pki (openssl, no network): ours, with an expired,
// a not yet valid and a revoked operator, and a foreign one with its own CAs.
class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/jig-security-test-XXXXXX";
    root_ = new std::string(mkdtemp(pattern));
    const std::string pki = std::string(JIG_SOURCE_DIR) + "/scripts/pki";
    const auto run = [](const std::string& command) {
      ASSERT_EQ(std::system((command + " >/dev/null").c_str()), 0) << command;
    };
    run(pki + " " + Dir() + " --operators alice:observer,bob:fixturer,sam:supervisor,rex:observer");
    run(pki + " " + Dir() + " --add old:fixturer --not-before 20200101000000Z --not-after " +
        "20210101000000Z");
    run(pki + " " + Dir() + " --add future:fixturer --not-before 20990101000000Z --not-after " +
        "21000101000000Z");
    run(pki + " " + Dir() + " --revoke rex");
    run(pki + " " + Foreign() + " --operators mallory:supervisor");
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*root_);
    delete root_;
  }
  static std::string Dir() { return *root_ + "/pki"; }
  static std::string Foreign() { return *root_ + "/foreign"; }
  static std::string* root_;
};
std::string* SecurityTest::root_ = nullptr;

// The message of the std::invalid_argument `f` throws.
template <typename F>
std::string Refusal(F f) {
  return test::ErrorOf([&] { f(); });
}

TEST_F(SecurityTest, AnOperatorLoadsItsRoleAndTheTopicsItMayWrite) {
  const SecurityIdentity alice = LoadSecurityIdentity(Dir(), "alice");
  EXPECT_EQ(alice.role, "observer");
  EXPECT_EQ(alice.certificate, Dir() + "/identities/alice.pem");
  EXPECT_EQ(alice.crl, Dir() + "/ca/identity_crl.pem");
  EXPECT_EQ(alice.writable_topics,
            (std::vector<std::string>{"jig/chat", "jig/estop", "jig/link_stats"}));
  EXPECT_TRUE(alice.MayWrite("jig/chat"));
  EXPECT_FALSE(alice.MayWrite("jig/fixtures"));
  EXPECT_EQ(alice.WriteRefusal("jig/facts"), "operator 'alice' (observer) may not write facts");
  EXPECT_EQ(alice.WriteRefusal("jig/fixtures"),
            "operator 'alice' (observer) may not write fixtures");
  // Room for the largest handshake of the deployment (5400 bytes passed between a
  // fixturer and a supervisor, 5300 failed), in whole KiB.
  EXPECT_GE(alice.handshake_bytes, 5400u);
  EXPECT_EQ(alice.handshake_bytes % 1024, 0u);
  EXPECT_EQ(LoadSecurityIdentity(Dir(), "jig-replay").handshake_bytes, alice.handshake_bytes);

  const SecurityIdentity bob = LoadSecurityIdentity(Dir(), "bob");
  EXPECT_EQ(bob.role, "fixturer");
  EXPECT_TRUE(bob.MayWrite("jig/fixtures"));
  EXPECT_TRUE(bob.MayWrite("jig/activity"));
  EXPECT_TRUE(bob.MayWrite("jig/facts"));
  EXPECT_TRUE(bob.MayWrite("jig/estop"));
  EXPECT_FALSE(bob.MayWrite("jig/executor_commands"));
  EXPECT_EQ(bob.WriteRefusal("jig/executor_commands"),
            "operator 'bob' (fixturer) may not write executor commands");

  const SecurityIdentity sam = LoadSecurityIdentity(Dir(), "sam");
  EXPECT_TRUE(sam.MayWrite("jig/executor_commands"));
  EXPECT_TRUE(sam.MayWrite("jig/plan_requests"));
  EXPECT_FALSE(sam.MayWrite("jig/plan_results"));
  // Teleprogramming drives the robot: a supervisor's station, not a fixturer's.
  EXPECT_TRUE(sam.MayWrite("jig/teleprog_commands"));
  EXPECT_FALSE(bob.MayWrite("jig/teleprog_commands"));
}

TEST_F(SecurityTest, ServicesWriteExactlyTheTopicsTheyOwn) {
  EXPECT_EQ(LoadSecurityIdentity(Dir(), "jig-planner").writable_topics,
            (std::vector<std::string>{"jig/plan_results"}));
  EXPECT_EQ(LoadSecurityIdentity(Dir(), "jig-executor").writable_topics,
            (std::vector<std::string>{"jig/robot_state", "jig/robot_description",
                                      "jig/executor_status", "jig/truth", "jig/teleprog_acks",
                                      "jig/teleprog_actual", "jig/link_stats"}));
  EXPECT_EQ(LoadSecurityIdentity(Dir(), "jig-store").writable_topics,
            (std::vector<std::string>{"jig/fixtures"}));
  EXPECT_EQ(LoadSecurityIdentity(Dir(), "jig-world").writable_topics,
            (std::vector<std::string>{"jig/world_map"}));
  EXPECT_TRUE(LoadSecurityIdentity(Dir(), "jig-recorder").writable_topics.empty());
  // jig-mission aborts the robot's work when a run fails.
  EXPECT_EQ(LoadSecurityIdentity(Dir(), "jig-mission").writable_topics,
            (std::vector<std::string>{"jig/executor_commands"}));
  // The simulator's truth is the judge's: only jig-mission and jig-recorder may read it.
  const auto denies_truth = [](const std::string& name) {
    std::ifstream in(Dir() + "/permissions/" + name + ".xml");
    std::stringstream xml;
    xml << in.rdbuf();
    const std::string text = xml.str();
    const auto deny = text.find("<deny_rule>");
    return deny != std::string::npos && deny < text.find("<allow_rule>") &&
           text.find("<topic>jig/truth</topic>", deny) < text.find("</deny_rule>");
  };
  for (const char* name : {"alice", "bob", "sam", "jig-executor", "jig-planner", "jig-store"})
    EXPECT_TRUE(denies_truth(name)) << name;
  for (const char* name : {"jig-mission", "jig-recorder"}) EXPECT_FALSE(denies_truth(name)) << name;
  const SecurityIdentity world = LoadSecurityIdentity(Dir(), "jig-world");
  EXPECT_EQ(world.role, "service");
  EXPECT_EQ(world.WriteRefusal("jig/fixtures"), "service 'jig-world' may not write fixtures");
}

TEST_F(SecurityTest, ExpiredNotYetValidAndRevokedCertificatesAreRefusedNamingTheFile) {
  EXPECT_EQ(Refusal([] { LoadSecurityIdentity(Dir(), "old"); }),
            "certificate " + Dir() + "/identities/old.pem expired on 2021-01-01 00:00:00 UTC");
  EXPECT_EQ(Refusal([] { LoadSecurityIdentity(Dir(), "future"); }),
            "certificate " + Dir() +
                "/identities/future.pem is not valid before 2099-01-01 00:00:00 UTC");
  const std::string revoked = Refusal([] { LoadSecurityIdentity(Dir(), "rex"); });
  const std::string start = "certificate " + Dir() + "/identities/rex.pem was revoked on 20";
  const std::string end = " UTC (" + Dir() + "/ca/identity_crl.pem)";
  EXPECT_EQ(revoked.substr(0, start.size()), start) << revoked;
  ASSERT_GT(revoked.size(), end.size());
  EXPECT_EQ(revoked.substr(revoked.size() - end.size()), end) << revoked;
}

TEST_F(SecurityTest, ACertificateOfAnotherCaIsRefused) {
  const std::string cert = Foreign() + "/identities/mallory.pem";
  EXPECT_EQ(Refusal([&] { CheckCertificate(cert, Dir() + "/ca/identity_ca.pem", ""); }),
            "certificate " + cert + " was not issued by " + Dir() + "/ca/identity_ca.pem");
  EXPECT_NO_THROW(CheckCertificate(cert, Foreign() + "/ca/identity_ca.pem",
                                   Foreign() + "/ca/identity_crl.pem"));
  // A revocation list of another CA is not taken on trust either.
  EXPECT_EQ(Refusal([&] {
              CheckCertificate(Dir() + "/identities/bob.pem", Dir() + "/ca/identity_ca.pem",
                               Foreign() + "/ca/identity_crl.pem");
            }),
            "revocation list " + Foreign() + "/ca/identity_crl.pem was not signed by " + Dir() +
                "/ca/identity_ca.pem");
}

TEST_F(SecurityTest, MissingIdentitiesAndFilesAreNamed) {
  EXPECT_EQ(
      Refusal([] { LoadSecurityIdentity(Dir(), "zed"); }),
      "no identity for 'zed' in " + Dir() + " (" + Dir() + "/identities/zed.pem cannot be read)");
  EXPECT_EQ(Refusal([] { LoadSecurityIdentity(*root_ + "/nothing", "alice"); }),
            "identity CA " + *root_ + "/nothing/ca/identity_ca.pem cannot be read");
  EXPECT_EQ(Refusal([] {
              CheckCertificate(Dir() + "/governance.xml", Dir() + "/ca/identity_ca.pem", "");
            }),
            "certificate " + Dir() + "/governance.xml is not a PEM certificate");
}

TEST_F(SecurityTest, TheSecurityOptionNeedsAPki) {
  EXPECT_THROW_MESSAGE(core::CheckSecurityDir(*root_),
                       "--security: '" + *root_ + "' is not a jig PKI (no " + *root_ +
                           "/ca/identity_ca.pem; make one with scripts/pki)");
  EXPECT_EQ(core::CheckSecurityDir(Dir() + "/./"), Dir());
}

TEST(SecurityNamesTest, IdentitiesAndTopicsAsPeopleSayThem) {
  EXPECT_EQ(IdentityOf("jig:alice"), "alice");
  EXPECT_EQ(IdentityOf("jig-planner"), "jig-planner");
  EXPECT_EQ(IdentityOf("jig-bench:A"), "A");
  EXPECT_EQ(TopicWhat("jig/executor_commands"), "executor commands");
  EXPECT_EQ(TopicWhat("jig/fixtures"), "fixtures");
}

}  // namespace
}  // namespace jig::dds
