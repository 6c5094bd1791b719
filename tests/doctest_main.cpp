#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#ifdef SOFTSERVO_OPENCV_SERIAL
// The ThreadSanitizer build (scripts/test-tsan.sh): OpenCV runs its parallel
// loops on the calling thread. On TBB's worker threads (OpenCV's backend
// here) they are ordered with the caller by TBB's own atomics, in a library
// built without TSan, so a buffer a worker allocated and the caller freed
// was reported as a race TSan cannot rule out; OpenCV's own threading is not
// what that build tests. OPENCV_FOR_THREADS_NUM=1 does not keep TBB from
// starting its workers; setNumThreads(0) does.
#include <opencv2/core/utility.hpp>

namespace {
const bool opencv_serial = (cv::setNumThreads(0), true);
}  // namespace
#endif
