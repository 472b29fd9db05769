#pragma once

#include <fcl/fcl.h>
#include <jig/robot/robot_model.h>

#include <memory>

namespace jig::collision {

/** The FCL geometry of a robot collision shape (box, cylinder or sphere, in metres),
 * centred on the shape's own frame as FCL's primitives are. Shared by the collision
 * checker and the simulator's contact model, so both see the same shapes. */
std::shared_ptr<fcl::CollisionGeometryd> FclGeometry(const robot::CollisionShape& s);

}  // namespace jig::collision
