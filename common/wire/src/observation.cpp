#include "tt/wire/observation.hpp"

#include "tt/v1/link.pb.h"

namespace tt::wire {

bool operator==(const Observation& a, const Observation& b) noexcept {
  if (a.sequence != b.sequence || a.capture_time != b.capture_time ||
      a.position_m != b.position_m || a.num_centres != b.num_centres ||
      a.position_sigma_m != b.position_sigma_m ||
      a.reprojection_error_px != b.reprojection_error_px) {
    return false;
  }
  for (std::uint32_t i = 0; i < a.num_centres && i < kMaxCameras; ++i) {
    const auto& ca = a.centres[i];
    const auto& cb = b.centres[i];
    if (ca.camera_id != cb.camera_id || ca.u_px != cb.u_px || ca.v_px != cb.v_px) {
      return false;
    }
  }
  return true;
}

void toProto(const Observation& in, tt::v1::BallObservation& out) {
  out.set_sequence(in.sequence);
  out.set_capture_time_ns(in.capture_time);
  out.set_x_m(in.position_m[0]);
  out.set_y_m(in.position_m[1]);
  out.set_z_m(in.position_m[2]);
  // Clear() on a repeated field keeps the allocated elements for reuse.
  out.mutable_centres()->Clear();
  const std::uint32_t n = in.num_centres < kMaxCameras ? in.num_centres : kMaxCameras;
  for (std::uint32_t i = 0; i < n; ++i) {
    auto* c = out.add_centres();
    c->set_camera_id(in.centres[i].camera_id);
    c->set_u_px(in.centres[i].u_px);
    c->set_v_px(in.centres[i].v_px);
  }
  out.set_position_sigma_m(in.position_sigma_m);
  out.set_reprojection_error_px(in.reprojection_error_px);
}

bool fromProto(const tt::v1::BallObservation& in, Observation& out) noexcept {
  out.sequence = in.sequence();
  out.capture_time = in.capture_time_ns();
  out.position_m = {in.x_m(), in.y_m(), in.z_m()};
  const auto total = static_cast<std::size_t>(in.centres_size());
  const std::size_t n = total < kMaxCameras ? total : kMaxCameras;
  out.num_centres = static_cast<std::uint32_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = in.centres(static_cast<int>(i));
    out.centres[i] = {c.camera_id(), c.u_px(), c.v_px()};
  }
  for (std::size_t i = n; i < kMaxCameras; ++i) out.centres[i] = {};
  out.position_sigma_m = in.position_sigma_m();
  out.reprojection_error_px = in.reprojection_error_px();
  return total <= kMaxCameras;
}

}  // namespace tt::wire
