// compiled with the NEON level's flags (AArch64)
#include "cnn_kernel_impl.inl"
int cnnKernelTestNeon(unsigned long long seed) { return kt::run<eeball::cnn::kernels::VNeon, eeball::cnn::kernels::VNeon>("neon", seed); }
