// libFuzzer target: from_json for bt::twin::TwinParameters (`simulate --params`).
//
// Text that is not JSON is rejected by nlohmann's parser before from_json runs; from_json must
// then reject every bad document with ConfigError. An accepted document must survive a round
// trip: to_json of the result reads back to the same JSON.
#include <nlohmann/json.hpp>

#include "fuzz/fuzz_common.h"
#include "twin/twin_parameters_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nlohmann::json j =
      nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  bt::fuzz::Guarded("twin::from_json", [&] {
    bt::twin::TwinParameters p;
    bt::twin::from_json(j, p);
    nlohmann::json again;
    bt::twin::to_json(again, p);
    bt::twin::TwinParameters q;
    try {
      bt::twin::from_json(again, q);
    } catch (const bt::Error& e) {
      std::fprintf(stderr, "fuzz finding: to_json output rejected: %s\n", e.what());
      std::abort();
    }
    nlohmann::json third;
    bt::twin::to_json(third, q);
    bt::fuzz::Check(third == again, "TwinParameters JSON round trip changed the document");
  });
  return 0;
}
