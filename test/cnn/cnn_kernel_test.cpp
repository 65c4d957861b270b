// Every SIMD kernel against the scalar reference on random values and several shapes.
//   cnn_kernel_test <level> [seed]     (exit 77 = level not compiled/supported: skipped)
#include <cstdio>
#include <cstdlib>
#include <string>

#include "eeball/cnn/BallNetwork.h"

#ifdef EEBALL_CNN_HAVE_SSE42
int cnnKernelTestSse42(unsigned long long seed);
#endif
#ifdef EEBALL_CNN_HAVE_AVX2
int cnnKernelTestAvx2(unsigned long long seed);
#endif
#ifdef EEBALL_CNN_HAVE_NEON
int cnnKernelTestNeon(unsigned long long seed);
#endif

int main(int argc, char** argv)
{
  if(argc < 2)
  {
    std::fprintf(stderr, "usage: %s <sse42|avx2|neon> [seed]\n", argv[0]);
    return 2;
  }
  const std::string level = argv[1];
  const unsigned long long seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 0x9E3779B97F4A7C15ull;
  eeball::cnn::Level l;
  if(!eeball::cnn::levelFromName(level, l) || l == eeball::cnn::Level::scalar)
  {
    std::fprintf(stderr, "unknown SIMD level %s\n", level.c_str());
    return 2;
  }
  if(!eeball::cnn::levelSupported(l))
  {
    std::printf("level %s not compiled or not supported by this CPU: skipped\n", level.c_str());
    return 77;
  }
#ifdef EEBALL_CNN_HAVE_SSE42
  if(l == eeball::cnn::Level::sse42)
    return cnnKernelTestSse42(seed);
#endif
#ifdef EEBALL_CNN_HAVE_AVX2
  if(l == eeball::cnn::Level::avx2)
    return cnnKernelTestAvx2(seed);
#endif
#ifdef EEBALL_CNN_HAVE_NEON
  if(l == eeball::cnn::Level::neon)
    return cnnKernelTestNeon(seed);
#endif
  return 77;
}
