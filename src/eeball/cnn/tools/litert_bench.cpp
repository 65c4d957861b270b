// LiteRT through its native C API (CompiledModel, CPU/XNNPACK, one thread) on the engine's test-vector
// patches, steady clock per call; and, in the same process, this engine at batch 30 (30 consecutive
// full passes per call: the engine has no batch call). Prints one JSON object. Built only when
// libLiteRt.so (the ai-edge-litert wheel) is found (src/eeball/cnn/CMakeLists.txt).
//
//   litert_bench --full F.tflite [--batch30 F.tflite] [--trivial F.tflite] [--vectors F]
//                [--stage1 F.eenn --stage2 F.eenn] [--measurements N] [--threads N]
//
// Batch 30: LiteRT (with and without the conversion) and this engine at every level run in 10
// interleaved blocks of calls, so that a shared machine's load falls on all of them alike.
//
// Input preparation (the same for every runtime timed here): the patches are uint8 [32][32][3]; the
// Keras network takes them as float 0..255 (it normalises inside). "full" and "batch30" include
// the uint8 -> float conversion into LiteRT's input buffer inside the timed call, as our engine
// converts inside its call; "*_run_only" convert outside and time LiteRtRunCompiledModel alone.
//
// The wheel ships no C headers: the few functions used are declared below from the public
// LiteRT C API (litert/c/litert_*.h); handles are opaque pointers, LiteRtStatus 0 is ok, and
// LiteRtRankedTensorType is only ever filled by LiteRT and passed back (kept in opaque storage).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <stdexcept>
#include <string>
#include <vector>

#include "eeball/cnn/BallNetwork.h"
#include "eeball/cnn/TestVectors.h"
#include "eeball/commandline/CommandLine.h"

extern "C"
{
  typedef int LiteRtStatus;
  typedef size_t LiteRtParamIndex;
  typedef int LiteRtHwAcceleratorSet;
  typedef struct LiteRtEnvironmentT* LiteRtEnvironment;
  typedef struct LiteRtModelT* LiteRtModel;
  typedef struct LiteRtSignatureT* LiteRtSignature;
  typedef struct LiteRtTensorT* LiteRtTensor;
  typedef struct LiteRtOptionsT* LiteRtOptions;
  typedef struct LiteRtOpaqueOptionsT* LiteRtOpaqueOptions;
  typedef struct LiteRtCompiledModelT* LiteRtCompiledModel;
  typedef struct LiteRtTensorBufferT* LiteRtTensorBuffer;
  typedef struct LiteRtTensorBufferRequirementsT* LiteRtTensorBufferRequirements;
  struct LiteRtRankedTensorType; // filled by LiteRT only

  LiteRtStatus LiteRtCreateEnvironment(int num_options, const void* options, LiteRtEnvironment* env);
  void LiteRtDestroyEnvironment(LiteRtEnvironment env);
  LiteRtStatus LiteRtCreateModelFromFile(LiteRtEnvironment env, const char* filename, LiteRtModel* model); // 2.x: env first
  void LiteRtDestroyModel(LiteRtModel model);
  LiteRtStatus LiteRtGetModelSignature(LiteRtModel model, LiteRtParamIndex index, LiteRtSignature* sig);
  LiteRtStatus LiteRtGetNumSignatureInputs(LiteRtSignature sig, LiteRtParamIndex* n);
  LiteRtStatus LiteRtGetNumSignatureOutputs(LiteRtSignature sig, LiteRtParamIndex* n);
  LiteRtStatus LiteRtGetSignatureInputTensorByIndex(LiteRtSignature sig, LiteRtParamIndex i, LiteRtTensor* t);
  LiteRtStatus LiteRtGetSignatureOutputTensorByIndex(LiteRtSignature sig, LiteRtParamIndex i, LiteRtTensor* t);
  LiteRtStatus LiteRtGetRankedTensorType(LiteRtTensor t, LiteRtRankedTensorType* type);
  LiteRtStatus LiteRtCreateOptions(LiteRtOptions* options);
  void LiteRtDestroyOptions(LiteRtOptions options);
  LiteRtStatus LiteRtSetOptionsHardwareAccelerators(LiteRtOptions options, LiteRtHwAcceleratorSet hw);
  LiteRtStatus LiteRtCreateOpaqueOptions(const char* identifier, void* payload, void (*destructor)(void*),
                                         LiteRtOpaqueOptions* options);
  LiteRtStatus LiteRtAddOpaqueOptions(LiteRtOptions options, LiteRtOpaqueOptions opaque);
  LiteRtStatus LiteRtCreateCompiledModel(LiteRtEnvironment env, LiteRtModel model, LiteRtOptions options,
                                         LiteRtCompiledModel* compiled);
  void LiteRtDestroyCompiledModel(LiteRtCompiledModel compiled);
  LiteRtStatus LiteRtGetCompiledModelInputBufferRequirements(LiteRtCompiledModel cm, LiteRtParamIndex sig,
                                                             LiteRtParamIndex i, LiteRtTensorBufferRequirements* r);
  LiteRtStatus LiteRtGetCompiledModelOutputBufferRequirements(LiteRtCompiledModel cm, LiteRtParamIndex sig,
                                                              LiteRtParamIndex i, LiteRtTensorBufferRequirements* r);
  LiteRtStatus LiteRtCreateManagedTensorBufferFromRequirements(LiteRtEnvironment env,
                                                               const LiteRtRankedTensorType* type,
                                                               LiteRtTensorBufferRequirements r,
                                                               LiteRtTensorBuffer* buffer);
  LiteRtStatus LiteRtGetTensorBufferHostMemory(LiteRtTensorBuffer buffer, void** addr);
  LiteRtStatus LiteRtGetTensorBufferPackedSize(LiteRtTensorBuffer buffer, size_t* size);
  void LiteRtDestroyTensorBuffer(LiteRtTensorBuffer buffer);
  LiteRtStatus LiteRtRunCompiledModel(LiteRtCompiledModel cm, LiteRtParamIndex sig, size_t n_in,
                                      LiteRtTensorBuffer* in, size_t n_out, LiteRtTensorBuffer* out);
}

namespace
{
using Clock = std::chrono::steady_clock;
constexpr int kHwAcceleratorCpu = 1; // kLiteRtHwAcceleratorCpu

void check(LiteRtStatus s, const char* what)
{
  if(s != 0)
    throw std::runtime_error(std::string(what) + " failed, LiteRtStatus " + std::to_string(s));
}

struct Stats
{
  double median, mean, min, max;
};

Stats stats(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  double sum = 0;
  for(double x : v)
    sum += x;
  return {v[v.size() / 2], sum / double(v.size()), v.front(), v.back()};
}

int threadCount()
{
  int n = 0;
  if(DIR* d = opendir("/proc/self/task"))
  {
    while(const dirent* e = readdir(d))
      n += e->d_name[0] != '.';
    closedir(d);
  }
  return n;
}

// one .tflite as a CompiledModel with host-memory buffers for every input and output
struct Runner
{
  LiteRtModel model = nullptr;
  LiteRtCompiledModel compiled = nullptr;
  std::vector<LiteRtTensorBuffer> in, out;
  std::vector<float*> inPtr, outPtr;
  std::vector<size_t> inFloats, outFloats;

  Runner(LiteRtEnvironment env, const std::string& path, int threads)
  {
    check(LiteRtCreateModelFromFile(env, path.c_str(), &model), ("LiteRtCreateModelFromFile " + path).c_str());
    LiteRtOptions options = nullptr;
    check(LiteRtCreateOptions(&options), "LiteRtCreateOptions");
    check(LiteRtSetOptionsHardwareAccelerators(options, kHwAcceleratorCpu), "LiteRtSetOptionsHardwareAccelerators");
    // CPU options travel as an opaque "cpu_options" item whose payload is a TOML C string
    // (litert/c/options/litert_cpu_options.cc builds it that way; that helper is not exported)
    const std::string toml = "num_threads = " + std::to_string(threads) + "\n";
    char* payload = static_cast<char*>(std::malloc(toml.size() + 1));
    std::memcpy(payload, toml.c_str(), toml.size() + 1);
    LiteRtOpaqueOptions cpu = nullptr;
    check(LiteRtCreateOpaqueOptions("cpu_options", payload, std::free, &cpu), "LiteRtCreateOpaqueOptions");
    check(LiteRtAddOpaqueOptions(options, cpu), "LiteRtAddOpaqueOptions");
    check(LiteRtCreateCompiledModel(env, model, options, &compiled), "LiteRtCreateCompiledModel");
    LiteRtDestroyOptions(options);
    LiteRtSignature sig = nullptr;
    check(LiteRtGetModelSignature(model, 0, &sig), "LiteRtGetModelSignature");
    LiteRtParamIndex nIn = 0, nOut = 0;
    check(LiteRtGetNumSignatureInputs(sig, &nIn), "LiteRtGetNumSignatureInputs");
    check(LiteRtGetNumSignatureOutputs(sig, &nOut), "LiteRtGetNumSignatureOutputs");
    for(int io = 0; io < 2; ++io)
      for(LiteRtParamIndex i = 0; i < (io ? nOut : nIn); ++i)
      {
        LiteRtTensor t = nullptr;
        check(io ? LiteRtGetSignatureOutputTensorByIndex(sig, i, &t) : LiteRtGetSignatureInputTensorByIndex(sig, i, &t),
              "LiteRtGetSignature*TensorByIndex");
        alignas(64) static unsigned char type[4096]; // opaque LiteRtRankedTensorType storage
        std::memset(type, 0, sizeof type);
        auto* tt = reinterpret_cast<LiteRtRankedTensorType*>(type);
        check(LiteRtGetRankedTensorType(t, tt), "LiteRtGetRankedTensorType");
        LiteRtTensorBufferRequirements req = nullptr;
        check(io ? LiteRtGetCompiledModelOutputBufferRequirements(compiled, 0, i, &req)
                 : LiteRtGetCompiledModelInputBufferRequirements(compiled, 0, i, &req),
              "LiteRtGetCompiledModel*BufferRequirements");
        LiteRtTensorBuffer b = nullptr;
        check(LiteRtCreateManagedTensorBufferFromRequirements(env, tt, req, &b), "LiteRtCreateManagedTensorBuffer");
        void* p = nullptr;
        check(LiteRtGetTensorBufferHostMemory(b, &p), "LiteRtGetTensorBufferHostMemory");
        size_t bytes = 0;
        check(LiteRtGetTensorBufferPackedSize(b, &bytes), "LiteRtGetTensorBufferPackedSize");
        (io ? out : in).push_back(b);
        (io ? outPtr : inPtr).push_back(static_cast<float*>(p));
        (io ? outFloats : inFloats).push_back(bytes / sizeof(float));
      }
  }
  ~Runner()
  {
    for(auto b : in)
      LiteRtDestroyTensorBuffer(b);
    for(auto b : out)
      LiteRtDestroyTensorBuffer(b);
    LiteRtDestroyCompiledModel(compiled);
    LiteRtDestroyModel(model);
  }
  void run() { check(LiteRtRunCompiledModel(compiled, 0, in.size(), in.data(), out.size(), out.data()), "LiteRtRunCompiledModel"); }
};

// uint8 [k][32][32][3] -> float 0..255, the input the Keras network takes
inline void toFloat(const std::uint8_t* src, float* dst, size_t n)
{
  for(size_t i = 0; i < n; ++i)
    dst[i] = float(src[i]);
}

template <class F>
Stats timeCalls(int n, F&& f)
{
  for(int i = 0; i < 1000; ++i)
    f(i);
  std::vector<double> t(n);
  for(int i = 0; i < n; ++i)
  {
    const auto a = Clock::now();
    f(i);
    const auto b = Clock::now();
    t[i] = std::chrono::duration<double, std::micro>(b - a).count();
  }
  return stats(t);
}

// timing with an untimed preparation before each call
template <class P, class F>
Stats timePrepared(int n, P&& prepare, F&& f)
{
  std::vector<double> t(n);
  for(int i = -1000; i < n; ++i)
  {
    prepare(i < 0 ? -i : i);
    const auto a = Clock::now();
    f();
    const auto b = Clock::now();
    if(i >= 0)
      t[i] = std::chrono::duration<double, std::micro>(b - a).count();
  }
  return stats(t);
}

void print(const char* name, const Stats& s, double scale = 1.0)
{
  std::printf("\"%s\": {\"median\": %.4f, \"mean\": %.4f, \"min\": %.4f, \"max\": %.4f}, ", name, s.median * scale,
              s.mean * scale, s.min * scale, s.max * scale);
}
volatile float sink;
} // namespace

int main(int argc, char** argv)
{
  std::string full, batch30, trivial, tv = "config/models/test_vectors.bin", s1, s2;
  int n = 3600, threads = 1;
  namespace cli = eeball::commandline;
  cli::CommandLine cl("litert_bench",
                      "LiteRT CompiledModel C API, CPU (XNNPACK), N threads, per-call steady clock; with --batch30 and\n"
                      "--stage1/--stage2 also this engine at batch 30 (its batch call: stage1Batch of 30 and stage2 of\n"
                      "each; and 30 consecutive full passes per call), interleaved with LiteRT's batch-30 calls.",
                      "--full F.tflite [--batch30 F.tflite] [--trivial F.tflite] [--vectors F] "
                      "[--stage1 F.eenn --stage2 F.eenn] [--measurements N] [--threads N]");
  CLI::App& app = cl.app();
  app.add_option("--full", full, "the full network (LiteRT)")->required()->type_name("F.tflite");
  app.add_option("--batch30", batch30, "the network at batch 30 (LiteRT)")->type_name("F.tflite");
  app.add_option("--trivial", trivial, "a trivial network: LiteRT's per-call overhead")->type_name("F.tflite");
  app.add_option("--vectors", tv, "the engine's test vectors (default config/models/test_vectors.bin)")->type_name("F");
  auto* stage1 = app.add_option("--stage1", s1, "this engine's stage 1")->type_name("F.eenn");
  auto* stage2 = app.add_option("--stage2", s2, "this engine's stage 2")->type_name("F.eenn");
  stage1->needs(stage2);
  stage2->needs(stage1);
  app.add_option("--measurements", n, "calls timed per figure (default 3600)")->check(cli::integerIn(1, 10000000));
  app.add_option("--threads", threads, "LiteRT's threads (default 1)")->check(cli::integerIn(1, 256));
  if(const auto exit = cl.parse(argc, argv))
    return *exit;
  try
  {
    const auto vec = eeball::cnn::TestVectors::read(tv);
    const int np = vec.count;
    LiteRtEnvironment env = nullptr;
    check(LiteRtCreateEnvironment(0, nullptr, &env), "LiteRtCreateEnvironment");
    const int threadsBefore = threadCount();
    std::printf("{\"measurements\": %d, \"patches\": %d, \"num_threads_option\": %d, ", n, np, threads);
    {
      Runner r(env, full, threads);
      if(r.inFloats.at(0) != 3072 || r.outFloats.at(0) < 3)
        throw std::runtime_error("full model: expected a [1,32,32,3] input and a 3-value output");
      std::printf("\"process_threads_before\": %d, \"process_threads_after_compile\": %d, ", threadsBefore, threadCount());
      double maxDiff = 0;
      for(int i = 0; i < std::min(np, 64); ++i)
      {
        toFloat(vec.patch(i), r.inPtr[0], 3072);
        r.run();
        for(int k = 0; k < 3; ++k)
          maxDiff = std::max(maxDiff, double(std::fabs(r.outPtr[0][k] - vec.full[std::size_t(i) * 3 + k])));
      }
      std::printf("\"full_max_abs_diff_vs_keras\": %.3g, ", maxDiff);
      print("full", timeCalls(n, [&](int i) {
              toFloat(vec.patch(i % np), r.inPtr[0], 3072);
              r.run();
              sink = r.outPtr[0][0];
            }));
      print("full_run_only", timePrepared(
                                 n, [&](int i) { toFloat(vec.patch(i % np), r.inPtr[0], 3072); },
                                 [&] {
                                   r.run();
                                   sink = r.outPtr[0][0];
                                 }));
    }
    if(!batch30.empty())
    {
      Runner r(env, batch30, threads);
      if(r.inFloats.at(0) != 30 * 3072 || r.outFloats.at(0) < 90)
        throw std::runtime_error("batch30 model: expected a [30,32,32,3] input and [30,3] output");
      std::vector<std::uint8_t> groups(std::size_t(np) * 3072 * 2); // wrap-around copy: any 30 in a row
      std::memcpy(groups.data(), vec.patches.data(), std::size_t(np) * 3072);
      std::memcpy(groups.data() + std::size_t(np) * 3072, vec.patches.data(), std::size_t(np) * 3072);
      auto group = [&](int i) { return groups.data() + std::size_t((i * 30) % np) * 3072; };
      double maxDiff = 0;
      toFloat(group(0), r.inPtr[0], 30 * 3072);
      r.run();
      for(int j = 0; j < 30; ++j)
        for(int k = 0; k < 3; ++k)
          maxDiff = std::max(maxDiff, double(std::fabs(r.outPtr[0][j * 3 + k] - vec.full[std::size_t(j) * 3 + k])));
      std::printf("\"batch30_max_abs_diff_vs_keras\": %.3g, ", maxDiff);
      // this engine in the same process: 30 consecutive full passes per call (no batch call yet)
      struct Ours
      {
        eeball::cnn::Level level;
        eeball::cnn::BallNetwork net;
        std::vector<double> t;   ///< 30 consecutive full() calls
        std::vector<double> tb;  ///< the batch call: stage1Batch of 30, then stage2 of each (the full CNN of 30)
      };
      eeball::cnn::FeatureBatch featureBatch(30);
      std::vector<const std::uint8_t*> batchPtrs(30);
      std::vector<Ours> ours;
      eeball::cnn::Scratch scratch;
      if(!s1.empty() && !s2.empty())
      {
        const auto base = eeball::cnn::BallNetwork::load(s1, s2);
        for(auto l : eeball::cnn::kLevels)
          if(eeball::cnn::levelSupported(l))
            ours.push_back({l, base.withLevel(l), {}, {}});
      }
      // interleaved blocks (LiteRT with conversion, LiteRT run only, ours per level), so that the
      // load of a shared machine falls on all of them alike
      const int blocks = 10, perBlock = std::max(20, n / 100);
      std::vector<double> tConv, tRun;
      auto timed = [&](std::vector<double>& t, int calls, auto&& prepare, auto&& f, bool keep) {
        for(int i = 0; i < calls; ++i)
        {
          prepare(i);
          const auto a = Clock::now();
          f(i);
          const auto b = Clock::now();
          if(keep)
            t.push_back(std::chrono::duration<double, std::micro>(b - a).count());
        }
      };
      auto none = [](int) {};
      auto ltConv = [&](int i) {
        toFloat(group(i), r.inPtr[0], 30 * 3072);
        r.run();
        sink = r.outPtr[0][0];
      };
      auto ltPrep = [&](int i) { toFloat(group(i), r.inPtr[0], 30 * 3072); };
      auto ltRun = [&](int) {
        r.run();
        sink = r.outPtr[0][0];
      };
      auto oursCall = [&](Ours& o) {
        return [&](int i) {
          const std::uint8_t* g = group(i);
          float acc = 0;
          for(int j = 0; j < 30; ++j)
            acc += o.net.full(g + std::size_t(j) * 3072, scratch).x;
          sink = acc;
        };
      };
      auto oursBatch = [&](Ours& o) {
        return [&](int i) {
          const std::uint8_t* g = group(i);
          for(int j = 0; j < 30; ++j)
            batchPtrs[j] = g + std::size_t(j) * 3072;
          o.net.stage1Batch(batchPtrs.data(), 30, featureBatch, scratch);
          float acc = 0;
          for(int j = 0; j < 30; ++j)
            acc += o.net.stage2(featureBatch, j, scratch).x;
          sink = acc;
        };
      };
      for(int blk = -1; blk < blocks; ++blk) // block -1: warm-up
      {
        const bool keep = blk >= 0;
        timed(tConv, perBlock, none, ltConv, keep);
        timed(tRun, perBlock, ltPrep, ltRun, keep);
        for(auto& o : ours)
        {
          const int calls = o.level == eeball::cnn::Level::scalar ? std::max(2, perBlock / 10) : perBlock;
          timed(o.t, calls, none, oursCall(o), keep);
          timed(o.tb, calls, none, oursBatch(o), keep);
        }
      }
      print("batch30_per_patch", stats(tConv), 1.0 / 30);
      print("batch30_per_patch_run_only", stats(tRun), 1.0 / 30);
      std::printf("\"batch30_calls\": %d, \"batch30_blocks\": %d, ", int(tConv.size()), blocks);
      if(!ours.empty())
      {
        for(const auto& [key, batched] : {std::pair{"ours_batch30_per_patch", true},
                                          std::pair{"ours_batch30_consecutive_per_patch", false}})
        {
          std::printf("\"%s\": {", key);
          for(std::size_t k = 0; k < ours.size(); ++k)
          {
            const std::vector<double>& t = batched ? ours[k].tb : ours[k].t;
            const Stats st = stats(t);
            std::printf("%s\"%s\": {\"median\": %.4f, \"mean\": %.4f, \"min\": %.4f, \"max\": %.4f, \"calls\": %d}",
                        k ? ", " : "", eeball::cnn::levelName(ours[k].level), st.median / 30, st.mean / 30,
                        st.min / 30, st.max / 30, int(t.size()));
          }
          std::printf("}, ");
        }
      }
    }
    if(!trivial.empty())
    {
      Runner r(env, trivial, threads);
      float x = 0;
      print("trivial", timeCalls(n, [&](int) {
              r.inPtr[0][0] = x;
              r.run();
              x = r.outPtr[0][0];
            }));
      sink = x;
    }
    std::printf("\"process_threads_end\": %d}\n", threadCount());
    LiteRtDestroyEnvironment(env);
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "litert_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
