// The lever valve's two fixtures as an operator places them on the valves scene.
#pragma once

namespace jig::testing {

inline constexpr const char* kLeverFixtures =
    "fixture create GraspCylinder LeverHandle radius=0.015 length=0.2 pregrasp_offset=0.12 "
    "pose=\"1.10 -0.67 1.00 0 0 0.7071067811865475 0.7071067811865476\"\n"
    "fixture create Axis LeverValve target=LeverHandle points=\"0 0.1 0; 0 0 0.1; 0 -0.1 0\" "
    "labels=\"min:0 max:90deg goal:90deg\" pose=\"1.10 -0.55 1.00 0 0 0\"\n";

}  // namespace jig::testing
