#pragma once
// Clocks. CPU time of the calling thread, for benchmarks: on a shared machine, work per CPU
// second tells what one uncontended core would do, where wall-clock rates depend on the load.
// And the current UTC time as manifests and lock files record it.
#include <string>

namespace rb {

double ThreadCpuSeconds();  // seconds of CPU time this thread has used (CLOCK_THREAD_CPUTIME_ID)

std::string UtcNow();  // now, UTC, ISO 8601 to the second: "2026-12-16T19:20:00Z"

}  // namespace rb
