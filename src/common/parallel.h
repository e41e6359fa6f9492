// Independent tasks on a few threads, with results that do not depend on the thread count.
#pragma once

#include <cstddef>

#include <functional>

namespace bt {

/// The thread count for a `jobs` option: `jobs` itself when > 0, else every core (at least 1).
int ResolveJobs(int jobs);

/// Calls task(i) for every i in [0, n) on min(jobs, n) threads, the calling thread among them
/// (jobs <= 1, n <= 1, or a call from inside another ParallelFor: in the calling thread, in
/// order, so nested loops never hold more than `jobs` threads). Tasks must be independent and
/// write only their own slot, so that the results are the same for every `jobs`. When tasks
/// throw, the exception of the lowest index that threw is rethrown: which error is reported
/// does not depend on the scheduling either.
void ParallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& task);

}  // namespace bt
