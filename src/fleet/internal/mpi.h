// The MPI side of a fleet run, isolated here (mpi.cc is the only file that includes <mpi.h>;
// without MPI at build time it throws a ConfigError saying so).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "fleet/internal/outcome.h"

namespace bt::fleet::internal {

/// The ranks of MPI_COMM_WORLD; MPI is initialised on first use and finalised at exit.
struct MpiWorld {
  int rank = 0;
  int size = 1;
};
MpiWorld MpiStart();

/// Rank 0: hands the rows of `dispenser` to ranks 1..size-1 as they finish (and to the
/// `local` pool of this process), and calls `commit` on this thread for every outcome.
/// Returns when every row handed out is back; tells the other ranks to stop. If `commit` or
/// `rows_ready` throws, the other ranks are still stopped before the exception propagates.
void MpiCoordinate(const std::vector<Row>& rows, Dispenser& dispenser, LocalPool& local,
                   std::size_t expected, const std::function<void(const RowOutcome&)>& commit);

/// Rank 0 when the rows could not be made: stops the other ranks.
void MpiStopWorkers();

/// Ranks other than 0: runs the rows rank 0 sends until it says stop.
void MpiServe(const RowJob& job);

}  // namespace bt::fleet::internal
