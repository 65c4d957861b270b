// perception_detector_test CASE: the cases of the files beside this one (TEST_CASE), one per ctest entry.
#include "../../common/Check.h"

int main(int argc, char** argv) { return testing_support::runRegisteredCases(argc, argv); }
