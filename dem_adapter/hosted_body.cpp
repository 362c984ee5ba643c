#include "hosted_body.hpp"

#include "pfc/core/assert.hpp"
#include "pfc/protocol/fields.hpp"
#include "pfc/rigidbody/kinematics_row.hpp"
#include "pfc/rigidbody/received_forces.hpp"
#include "pfc/rigidbody/window_fluid_wrench.hpp"

namespace pfc::dem {
namespace {
using pfc::protocol::fields::BodyKinematics;
using pfc::protocol::fields::BodyTraction;
}  // namespace

HostedBody::HostedBody(const rigidbody::BodyConfig& config, BodyCoupling& mesh, bool fluid_coupled, int chunk_steps,
                       double dem_dt)
    : mesh_(mesh),
      body_(config),
      trajectory_(config.trajectory),
      guard_(config.guard),
      fluid_coupled_(fluid_coupled),
      chunk_steps_(chunk_steps),
      dem_dt_(dem_dt) {
  PFC_ASSERT(chunk_steps > 0 && dem_dt > 0, "chunk of {} steps of {} s", chunk_steps, dem_dt);
  const rigidbody::RigidState s = body_.shape_state();
  mesh_.start_hosted(s.x, s.q);
  trajectory_.write(body_.row());
}

void HostedBody::start_window(const pfc::client::Participant& p, const pfc::client::Window& w) {
  fluid_ = {};
  if (fluid_coupled_) {
    std::optional<rigidbody::Wrench> received;
    if (p.has(BodyTraction::name)) {
      const auto view = p.read(BodyTraction::name);
      received = rigidbody::wrench_from_field(view.f64(), view.count(), BodyTraction::name, view.header->sync_point);
    }
    fluid_ = rigidbody::window_fluid_wrench(body_, received, guard_, w.index);
  }
  body_.begin_window();
}

void HostedBody::before_chunk(int steps) {
  body_.advance_part(steps * dem_dt_, 1, fluid_, contact_);
  const rigidbody::RigidState s = body_.shape_state();
  mesh_.move_to(s.x, s.q, steps);
}

void HostedBody::after_chunk(const std::array<double, 6>& contact) {
  contact_.force = Vector3d(contact[0], contact[1], contact[2]);
  contact_.torque = Vector3d(contact[3], contact[4], contact[5]);
  ++chunks_;
}

void HostedBody::finish_window(pfc::client::Participant& p) {
  const auto row = rigidbody::kinematics_row(body_.shape_state());
  p.write(BodyKinematics::name, row.data(), row.size());
  trajectory_.write(body_.row());
}

}  // namespace pfc::dem
