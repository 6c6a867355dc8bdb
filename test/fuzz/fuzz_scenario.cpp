// cp-world's scenario reader on arbitrary text. It promises to accept a
// valid scenario or throw ScenarioError naming the field; any other
// exception, or a crash, is a finding. An accepted scenario stays inside its
// documented capacities.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1 << 20)
        return 0;
    try {
        cpw::Scenario sc = cpw::parse_scenario(std::string(reinterpret_cast<const char *>(data), size));
        FZ_CHECK(sc.vehicles.size() <= static_cast<size_t>(cpw::kMaxWorldVehicles));
        FZ_CHECK(sc.pedestrians.size() <= static_cast<size_t>(cpw::kMaxWorldPedestrians));
    } catch (const cpw::ScenarioError &) {
    }
    return 0;
}
