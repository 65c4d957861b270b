// compiled with the AVX2 level's flags (-mavx2 -mfma)
#include "cnn_kernel_impl.inl"
int cnnKernelTestAvx2(unsigned long long seed) { return kt::run<eeball::cnn::kernels::VAvx, eeball::cnn::kernels::VSseFma>("avx2", seed); }
