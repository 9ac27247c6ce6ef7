// Module calls: answered in order, each executed once (resends answered from the cache), errors
// carried back, and a client that notices its module's process is gone.
#include "macsi/middleware/module_service.h"

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "macsi/common/error.h"
#include "macsi/middleware/test/test_util.h"

namespace macsi::middleware {
namespace {

using testing::UseOwnDomain;

// A module serving "add" (a counter) and "fail" on its own participant and thread.
class Module {
 public:
  explicit Module(const std::string& name) : participant_(std::make_unique<Participant>(name, ParticipantConfig{})) {
    server_ = std::make_unique<ModuleServer>(*participant_, ModuleServiceTopics{"test/module"},
                                             [this](const msg::ModuleRequest& r, msg::ModuleReply* reply) {
                                               if (r.op == "fail") Fail("no such thing");
                                               // long enough for the client to resend meanwhile
                                               std::this_thread::sleep_for(std::chrono::milliseconds(150));
                                               executed_++;
                                               reply->results = std::to_string(executed_.load());
                                               reply->images = r.images;
                                               reply->state = r.state;
                                             });
    thread_ = std::thread([this] {
      while (!stop_) server_->Serve(0.05);
    });
  }
  ~Module() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    server_.reset();
    participant_.reset();
  }
  int executed() const { return executed_; }

 private:
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<ModuleServer> server_;
  std::atomic<int> executed_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(MiddlewareModuleCalls, CallsAreAnsweredInOrderAndExecutedOnce) {
  UseOwnDomain();
  Module module("module");
  Participant p("conductor", {});
  ModuleClientConfig config;
  config.retry_period_s = 0.04;  // resends during each call: the server must still execute it once
  ModuleClient client(p, {"test/module"}, "module", "conductor-1", config);
  ASSERT_TRUE(client.WaitForServer(20));
  for (int i = 1; i <= 5; ++i) {
    msg::ModuleRequest r;
    r.op = "add";
    r.state = {1, 2, 3};
    msg::Image im;
    im.height = 1;
    im.width = 2;
    im.encoding = "mono8";
    im.step = 2;
    im.data = {7, 8};
    r.images.push_back(im);
    const msg::ModuleReply reply = client.Call(r);
    EXPECT_TRUE(reply.ok);
    EXPECT_EQ(reply.results, std::to_string(i));
    EXPECT_EQ(reply.state, (std::vector<uint8_t>{1, 2, 3}));
    ASSERT_EQ(reply.images.size(), 1u);
    EXPECT_EQ(reply.images[0].data, (std::vector<uint8_t>{7, 8}));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // late resends, if any
  EXPECT_EQ(module.executed(), 5);
}

TEST(MiddlewareModuleCalls, ErrorsComeBackNamingTheModuleAndTheCall) {
  UseOwnDomain();
  Module module("module");
  Participant p("conductor", {});
  ModuleClient client(p, {"test/module"}, "module", "conductor-1");
  ASSERT_TRUE(client.WaitForServer(20));
  msg::ModuleRequest r;
  r.op = "fail";
  try {
    client.Call(r);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("module 'module': fail: no such thing"), std::string::npos) << e.what();
  }
}

TEST(MiddlewareModuleCalls, ACallToAModuleThatIsGoneFailsNamingIt) {
  UseOwnDomain();
  auto module = std::make_unique<Module>("perception");
  Participant p("conductor", {});
  ModuleClient client(p, {"test/module"}, "perception", "conductor-1");
  ASSERT_TRUE(client.WaitForServer(20));
  module->Stop();  // its participant leaves
  const auto t0 = std::chrono::steady_clock::now();
  msg::ModuleRequest r;
  r.op = "add";
  try {
    client.Call(r);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("module 'perception' is gone"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
}

}  // namespace
}  // namespace macsi::middleware
