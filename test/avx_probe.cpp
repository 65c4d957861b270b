// Negative control of build.no_avx (test/CMakeLists.txt): a program compiled with -mavx2 that holds
// AVX (VEX) instructions for sure. It is never run, only disassembled by check_no_avx_binaries.sh,
// which must reject it.
#include <immintrin.h>

int main(int argc, char**)
{
  volatile float in = static_cast<float>(argc);
  __m256 a = _mm256_set1_ps(in);
  __m256 b = _mm256_add_ps(a, _mm256_mul_ps(a, a));
  return static_cast<int>(_mm256_cvtss_f32(b));
}
