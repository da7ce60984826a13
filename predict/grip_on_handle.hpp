#pragma once
/// \file
/// The lifting tasks' grip constraint: the grip point (the hand's centre of
/// mass) minus the box handle, world x and z [m]. One functor for the spine
/// and the whole-body lifter, whose shared state both have `work` (a
/// PerScalar workspace with model, data and q), `load_positions(work, x)`
/// (the model's q from the task's state), `body.hand_body`, `body.grip` and
/// `handle`.

#include <memory>

#include "model/kinematics.hpp"

namespace bodytwin::predict {

template <typename Shared>
struct GripOnHandle {
  std::shared_ptr<Shared> s;
  template <typename T>
  void operator()(const T&, const T* x, const T*, const T*, T* g) const {
    auto& w = s->work.template get<T>();
    s->load_positions(w, x);
    forward_kinematics(w.model, w.data, w.q);
    const Vec3<T> pos = point_position(w.data, s->body.hand_body, Vec3<T>(s->body.grip.template cast<T>()));
    g[0] = pos.x() - s->handle.x();
    g[1] = pos.z() - s->handle.z();
  }
};

}  // namespace bodytwin::predict
