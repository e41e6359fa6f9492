#include "fleet/internal/outcome.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/temp_dir.h"

namespace bt::fleet::internal {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw IoError("cannot read back '" + p.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

RowOutcome Failed(std::size_t index, const std::string& error, ExitCode code) {
  RowOutcome o;
  o.index = index;
  o.error = error;
  o.exit_code = static_cast<int>(code);
  return o;
}

}  // namespace

std::string Serialize(const RowOutcome& o) {
  json files = json::array();
  for (const auto& [name, bytes] : o.files)
    files.push_back(
        {{"name", name},
         {"bytes", json::binary(std::vector<std::uint8_t>(bytes.begin(), bytes.end()))}});
  json inputs = json::array();
  for (const auto& in : o.inputs) inputs.push_back({{"path", in.path}, {"sha256", in.sha256}});
  const json j = {
      {"index", o.index},       {"ok", o.ok},       {"error", o.error}, {"exit_code", o.exit_code},
      {"headline", o.headline}, {"inputs", inputs}, {"files", files},   {"seconds", o.seconds}};
  const std::vector<std::uint8_t> cbor = json::to_cbor(j);
  return std::string(cbor.begin(), cbor.end());
}

RowOutcome Deserialize(const std::string& bytes) {
  const json j = json::from_cbor(bytes.begin(), bytes.end());
  RowOutcome o;
  o.index = j.at("index").get<std::size_t>();
  o.ok = j.at("ok").get<bool>();
  o.error = j.at("error").get<std::string>();
  o.exit_code = j.at("exit_code").get<int>();
  o.headline = j.at("headline");
  for (const auto& in : j.at("inputs"))
    o.inputs.push_back({in.at("path").get<std::string>(), in.at("sha256").get<std::string>()});
  for (const auto& f : j.at("files")) {
    const auto& b = f.at("bytes").get_binary();
    o.files.emplace_back(f.at("name").get<std::string>(), std::string(b.begin(), b.end()));
  }
  o.seconds = j.at("seconds").get<double>();
  return o;
}

std::vector<InputChecksum> ChecksumInputs(const RowInputs& inputs) {
  std::vector<InputChecksum> out;
  for (const auto& f : inputs.files)
    out.push_back({f.lexically_relative(inputs.base).generic_string(), Sha256File(f)});
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
  return out;
}

RowOutcome ExecuteRow(const Row& row, std::size_t index, const RowJob& job) {
  const auto start = std::chrono::steady_clock::now();
  RowOutcome o;
  o.index = index;
  try {
    if (job.inputs) o.inputs = ChecksumInputs(job.inputs(row));
    const TempDir stage("bt-fleet-row");
    o.headline = job.run(row, stage.path());
    std::vector<fs::path> written;
    for (const auto& e : fs::recursive_directory_iterator(stage.path()))
      if (e.is_regular_file()) written.push_back(e.path());
    std::sort(written.begin(), written.end());
    for (const auto& p : written)
      o.files.emplace_back(p.lexically_relative(stage.path()).generic_string(), ReadBytes(p));
    o.ok = true;
  } catch (const Error& e) {
    o = Failed(index, e.what(), e.exit_code());
  } catch (const std::exception& e) {
    o = Failed(index, std::string("internal error: ") + e.what(), ExitCode::kInternal);
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::optional<std::size_t> Dispenser::Next() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (cancelled_ || next_ >= todo_.size()) return std::nullopt;
  return todo_[next_++];
}

void Dispenser::Cancel() {
  const std::lock_guard<std::mutex> lock(mutex_);
  cancelled_ = true;
}

struct LocalPool::State {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<RowOutcome> done;
  std::atomic<bool> cancelled{false};
  std::vector<std::thread> threads;
};

LocalPool::LocalPool(int threads, std::function<std::optional<std::size_t>()> next,
                     std::function<RowOutcome(std::size_t)> execute)
    : state_(std::make_unique<State>()) {
  for (int t = 0; t < threads; ++t) {
    state_->threads.emplace_back([s = state_.get(), next, execute] {
      while (!s->cancelled) {
        const std::optional<std::size_t> i = next();
        if (!i) break;
        RowOutcome o = execute(*i);
        const std::lock_guard<std::mutex> lock(s->mutex);
        s->done.push_back(std::move(o));
        s->ready.notify_one();
      }
    });
  }
}

LocalPool::~LocalPool() {
  Cancel();
  for (auto& t : state_->threads) t.join();
}

void LocalPool::Cancel() { state_->cancelled = true; }

std::optional<RowOutcome> LocalPool::Pop(int wait_ms) {
  std::unique_lock<std::mutex> lock(state_->mutex);
  state_->ready.wait_for(lock, std::chrono::milliseconds(wait_ms),
                         [&] { return !state_->done.empty(); });
  if (state_->done.empty()) return std::nullopt;
  RowOutcome o = std::move(state_->done.front());
  state_->done.pop_front();
  return o;
}

}  // namespace bt::fleet::internal
