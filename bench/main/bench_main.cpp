// anima-bench's main. The allocator is kept warm, as the parse goal's reference figure
// assumes (pugixml parses 1.6 GB/s "with a warm allocator", issue 2): glibc otherwise hands
// the top of the heap back to the kernel whenever a benchmark iteration frees what it built
// (the 10 MB run frees some 100 MB of plans), and the next iteration pays a page fault per
// 4 KiB to get it back, which measures the kernel, not the code. docs/BENCHMARKS.md gives
// both figures. ANIMA_BENCH_TRIM=1 keeps glibc's default.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdlib>
#include <cstring>

int main(int argc, char** argv) {
  const char* trim = std::getenv("ANIMA_BENCH_TRIM");
  if (!trim || std::strcmp(trim, "1") != 0) mallopt(M_TRIM_THRESHOLD, 1 << 30);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
