// The test harness's own cases (Check.h): one that passes, and the three ways a case fails (a check
// that fails, no check at all, an exception). ctest runs each and expects its exit code.
#include <stdexcept>

#include "Check.h"

TEST_CASE(passes) { CHECK(1 + 1 == 2); }

TEST_CASE(check_fails) { CHECK(1 + 1 == 3); }

TEST_CASE(no_check)
{
  // deliberately checks nothing: the harness must fail it
}

TEST_CASE(throws) { throw std::runtime_error("thrown on purpose"); }

int main(int argc, char** argv) { return testing_support::runRegisteredCases(argc, argv); }
