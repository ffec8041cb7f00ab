// A learner that cannot bind says which address and what to do.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "common/net/sockets.h"

using namespace irvic;

TEST(ControlServerBind, AnAddressInUseIsAnErrorNamingTheAddressAndTheWayOut) {
  net::ControlServer first(1 << 16);
  const std::string endpoint = first.bind("tcp://127.0.0.1:*");
  net::ControlServer second(1 << 16);
  try {
    second.bind(endpoint);
    ADD_FAILURE() << "a second bind of " << endpoint << " succeeded";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(endpoint), std::string::npos) << what;
    EXPECT_NE(what.find("another process listens there"), std::string::npos) << what;
  }
}
