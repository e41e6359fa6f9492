// The only file that talks MPI. Protocol (tags below): every worker rank sends kReady once,
// then gets kWork (a row) or kStop; after each row it sends kResult (the outcome with its
// files), which also asks for the next row. Rank 0's main thread does all MPI calls
// (MPI_THREAD_FUNNELED); its local pool runs rows beside it.
#include "fleet/internal/mpi.h"

#include <limits>
#include <string>

#ifdef BT_HAVE_MPI
#include <mpi.h>
#endif

namespace bt::fleet::internal {

#ifndef BT_HAVE_MPI

MpiWorld MpiStart() {
  throw ConfigError(
      "this process was started by mpirun (OMPI_COMM_WORLD_SIZE is set), but bearingtwin was built "
      "without MPI: install libopenmpi-dev (scripts/setup.sh) and rebuild, or run without mpirun");
}
void MpiCoordinate(const std::vector<Row>&, Dispenser&, LocalPool&, std::size_t,
                   const std::function<void(const RowOutcome&)>&) {
  MpiStart();
}
void MpiStopWorkers() {}
void MpiServe(const RowJob&) { MpiStart(); }

#else

namespace {

using nlohmann::json;

enum Tag : int { kReady = 1, kWork = 2, kStop = 3, kResult = 4 };

// MPI_Finalize at exit, after every MPI call of the run.
struct Finalizer {
  ~Finalizer() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
};

void Check(int rc, const char* what) {
  if (rc != MPI_SUCCESS)
    throw IoError(std::string("MPI ") + what + " failed (code " + std::to_string(rc) + ")");
}

void SendBytes(const std::string& bytes, int dest, int tag) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw IoError("a row's outputs exceed 2 GiB, more than one MPI message carries");
  Check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD),
        "send");
}

std::string ReceiveBytes(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_BYTE, &count);
  std::string bytes(static_cast<std::size_t>(count), '\0');
  Check(MPI_Recv(bytes.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "receive");
  return bytes;
}

std::string RowMessage(const Row& row, std::size_t index) {
  const json j = {{"index", index}, {"id", row.id}, {"where", row.where}, {"cells", row.cells}};
  const auto cbor = json::to_cbor(j);
  return std::string(cbor.begin(), cbor.end());
}

// Sends the next row to `rank`, or kStop when none is left; returns whether a row went.
bool HandOut(const std::vector<Row>& rows, Dispenser& dispenser, int rank) {
  if (const auto i = dispenser.Next()) {
    SendBytes(RowMessage(rows[*i], *i), rank, kWork);
    return true;
  }
  SendBytes("", rank, kStop);
  return false;
}

}  // namespace

MpiWorld MpiStart() {
  static MpiWorld world = [] {
    int provided = 0;
    Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "init");
    static Finalizer finalizer;
    MpiWorld w;
    MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &w.size);
    return w;
  }();
  return world;
}

void MpiCoordinate(const std::vector<Row>& rows, Dispenser& dispenser, LocalPool& local,
                   std::size_t expected, const std::function<void(const RowOutcome&)>& commit) {
  const MpiWorld world = MpiStart();
  int running = world.size - 1;  // Worker ranks not yet told to stop.
  std::size_t received = 0;
  bool failed = false;
  std::exception_ptr error;
  // Until every row is back and every worker is stopped. After an error, workers still get
  // their kStop (and their last results are dropped), so that mpirun can end cleanly.
  while (running > 0 || (!failed && received < expected)) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) {
      const std::string bytes = ReceiveBytes(status);
      if (status.MPI_TAG == kResult && !failed) {
        ++received;
        try {
          commit(Deserialize(bytes));
        } catch (...) {
          error = std::current_exception();
          failed = true;
          dispenser.Cancel();
          local.Cancel();
        }
      }
      if (!HandOut(rows, dispenser, status.MPI_SOURCE)) --running;
    }
    if (!failed) {
      if (auto o = local.Pop(flag ? 0 : 2)) {
        ++received;
        try {
          commit(*o);
        } catch (...) {
          error = std::current_exception();
          failed = true;
          dispenser.Cancel();
          local.Cancel();
        }
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

void MpiStopWorkers() {
  const MpiWorld world = MpiStart();
  for (int stopped = 0; stopped < world.size - 1; ++stopped) {
    MPI_Status status;
    Check(MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status), "probe");
    ReceiveBytes(status);
    SendBytes("", status.MPI_SOURCE, kStop);
  }
}

void MpiServe(const RowJob& job) {
  SendBytes("", 0, kReady);
  for (;;) {
    MPI_Status status;
    Check(MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status), "probe");
    const std::string bytes = ReceiveBytes(status);
    if (status.MPI_TAG == kStop) return;
    const json j = json::from_cbor(bytes.begin(), bytes.end());
    Row row;
    row.id = j.at("id").get<std::string>();
    row.where = j.at("where").get<std::string>();
    row.cells = j.at("cells").get<std::map<std::string, std::string> >();
    SendBytes(Serialize(ExecuteRow(row, j.at("index").get<std::size_t>(), job)), 0, kResult);
  }
}

#endif

}  // namespace bt::fleet::internal
