#include "embree_scene.h"

#include <cmath>
#include <mutex>

#include "reconplan/util/error.h"

namespace reconplan::cpu {

namespace {
struct ErrorSink {
  std::mutex mutex;
  std::string message;
};
ErrorSink& error_sink() {
  static ErrorSink sink;
  return sink;
}
void on_embree_error(void*, RTCError code, const char* str) {
  auto& sink = error_sink();
  std::lock_guard lock(sink.mutex);
  sink.message = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (str ? str : "");
}
}  // namespace

EmbreeScene::EmbreeScene(const TriangleMesh& mesh) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) {
    throw DeviceError("cpu backend: could not create an Embree device (error " +
                      std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) +
                      "); check that libembree3 supports this CPU");
  }
  rtcSetDeviceErrorFunction(device_, on_embree_error, nullptr);
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  if (!mesh.empty()) {
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree reads vertex buffers with 16-byte loads: one spare float at the end.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.num_vertices() + 1));
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.num_triangles()));
    check("allocating the proxy buffers");
    for (std::size_t i = 0; i < mesh.num_vertices(); ++i) {
      for (int a = 0; a < 3; ++a) v[3 * i + a] = mesh.vertices[i][a];
    }
    v[3 * mesh.num_vertices()] = v[3 * mesh.num_vertices() + 1] = v[3 * mesh.num_vertices() + 2] = 0.0f;
    for (std::size_t i = 0; i < mesh.num_triangles(); ++i) {
      for (int a = 0; a < 3; ++a) t[3 * i + a] = static_cast<unsigned>(mesh.triangles[i][a]);
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(scene_);
  check("building the BVH of the proxy");
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeScene::check(const char* what) const {
  const RTCError err = rtcGetDeviceError(device_);
  if (err == RTC_ERROR_NONE) return;
  std::string message;
  {
    auto& sink = error_sink();
    std::lock_guard lock(sink.mutex);
    message = sink.message;
  }
  throw DeviceError(std::string("cpu backend: ") + what + " failed: " + message +
                    (err == RTC_ERROR_OUT_OF_MEMORY ? " (out of memory: use a coarser proxy)" : ""));
}

void EmbreeScene::occluded_stream(RTCRay* rays, std::size_t n) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded1M(scene_, &context, rays, static_cast<unsigned>(n), sizeof(RTCRay));
}

void EmbreeScene::occluded_single(RTCRay* rays, std::size_t n) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (std::size_t i = 0; i < n; ++i) rtcOccluded1(scene_, &context, &rays[i]);
}

Hit EmbreeScene::intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = ray.origin.x(), rh.ray.org_y = ray.origin.y(), rh.ray.org_z = ray.origin.z();
  rh.ray.dir_x = ray.direction.x(), rh.ray.dir_y = ray.direction.y(), rh.ray.dir_z = ray.direction.z();
  rh.ray.tnear = ray.t_min;
  rh.ray.tfar = ray.t_max;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rh);
  Hit hit;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.t = rh.ray.tfar;
    hit.triangle = rh.hit.primID;
    hit.u = rh.hit.u;
    hit.v = rh.hit.v;
  }
  return hit;
}

std::string EmbreeScene::version() const {
  const auto v = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_VERSION);
  return std::to_string(v / 10000) + "." + std::to_string((v / 100) % 100) + "." + std::to_string(v % 100);
}

}  // namespace reconplan::cpu
