#pragma once
// CPU time of the calling thread, for benchmarks: on a shared machine, work per CPU second
// tells what one uncontended core would do, where wall-clock rates depend on the load.
namespace rb {

double ThreadCpuSeconds();  // seconds of CPU time this thread has used (CLOCK_THREAD_CPUTIME_ID)

}  // namespace rb
