// compiled with the SSE4.2 level's flags (-march=silvermont)
#include "cnn_kernel_impl.inl"
int cnnKernelTestSse42(unsigned long long seed) { return kt::run<eeball::cnn::kernels::VSse, eeball::cnn::kernels::VSse>("sse42", seed); }
