// The shared main() of the GJK and checker benchmarks (bench_main.cpp). Their cases depend on
// files read at run time (robot meshes, the sample model), so each program registers them in
// its registerAll() instead of with static BENCHMARK macros.
#pragma once

namespace ssch::bench {

/// Registers every case of the benchmark program; called once by main() before the run. Defined
/// by each program.
void registerAll();

}  // namespace ssch::bench
