// Default device entry points of the Heuristic interface: a heuristic built without nvcc has no
// kernels, so a device backend that asks for them gets one clear error instead of a crash.
#include "reconplan/engine/heuristic.h"

#include "reconplan/util/error.h"

namespace reconplan {

namespace {
[[noreturn]] void no_device_code(const char* entry_point) {
  throw DeviceError(std::string("heuristic entry point ") + entry_point +
                    ": this heuristic was built without CUDA (nvcc was not found when it was compiled); "
                    "rebuild with the CUDA toolkit installed or use the cpu backend");
}
}  // namespace

void Heuristic::device_sample_values(const ObservationListsView&, const std::uint32_t*, std::uint32_t, float*,
                                     void*) const {
  no_device_code("device_sample_values");
}

void Heuristic::device_ray_gains(const ObservationListsView&, const RayGainQuery*, std::uint32_t, float*,
                                 void*) const {
  no_device_code("device_ray_gains");
}

}  // namespace reconplan
