#include "master/manipulator3_device.hpp"

namespace forcelink::master {

namespace {
Manipulator3Params without_obstacles(Manipulator3Params p) {
  p.obstacles.clear();  // the master arm moves in free space: the environment is the slave's
  return p;
}
}  // namespace

Rig Manipulator3Device::rig(const Manipulator3DeviceSettings& settings, const DeviceContext& context) {
  return simulated_rig<Manipulator3Device>(settings, context.limits);
}

Manipulator3Device::Manipulator3Device(const Manipulator3DeviceSettings& settings, const DeviceLimits& limits)
    : arm_(without_obstacles(settings.arm)), hand_(settings.hand), limits_(limits) {}

HandleState Manipulator3Device::read() const {
  HandleState h;
  h.position = arm_.joints();
  h.velocity = arm_.rates();
  h.velocity_measured = true;
  return h;
}

void Manipulator3Device::render(const Vec3& force, double dt) {
  const Vec3 q = arm_.joints();
  const Eigen::Matrix3d J = arm_.kinematics().jacobian(q);
  hand_force_.setZero();
  if (next_ < hand_.targets.size()) {
    const Vec3 error = hand_.targets[next_].at_m - arm_.kinematics().tip(q);
    hand_force_ = hand_.stiffness_npm * error - hand_.damping_nspm * (J * arm_.rates());
    cap_magnitude(hand_force_, hand_.max_force_n);
    within_s_ = error.norm() <= hand_.tolerance_m ? within_s_ + dt : 0.0;
    if (within_s_ >= hand_.dwell_s) ++next_, within_s_ = 0.0;
  }
  // The hand's effort and the rendered one, both held over the tick.
  arm_.step(J.transpose() * hand_force_ + force, dt);
  t_ += dt;
}

bool Manipulator3Device::finished() const {
  return next_ >= hand_.targets.size() || t_ >= hand_.time_limit_s;
}

const char* Manipulator3Device::end_reason() const {
  return next_ >= hand_.targets.size() ? kTaskFinished : "time limit of the reaching script";
}

}  // namespace forcelink::master
