// The main() of every benchmark program: Google Benchmark's, after the
// allocator setting the flightid program uses (flightid/core/memory.h), so
// the figures are those a user of the command line sees.
#include <benchmark/benchmark.h>

#include "flightid/core/memory.h"

int main(int argc, char** argv) {
  flightid::RetainFreedMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
