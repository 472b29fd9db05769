// A toy arm for tests of collision checking and planning on a robot small
// enough to reason about by hand.
#pragma once

#include <support/urdf_text.h>

#include <string>

namespace jig::test {

// A toy arm: a base block, an arm turning about z above it, a hand pitching at
// the arm's tip. Folded back (j2 = 135 deg) the hand dips into the base.
inline std::string ToyUrdf(bool disable_base_hand = false) {
  return std::string(R"(<?xml version="1.0"?>
<robot name="toy">
  <link name="base">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.4 0.2"/></geometry></collision>
  </link>
  <link name="arm">
    <collision><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.04 0.04"/></geometry></collision>
  </link>
  <link name="hand">
    <collision><origin xyz="0.225 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.02" length="0.45"/></geometry></collision>
  </link>
)") +
         JointXml("j1", "revolute", "base", "arm", "0 0 0.3", "0 0 1",
                  R"(lower="-3.1" upper="3.1" effort="10" velocity="1")") +
         JointXml("j2", "revolute", "arm", "hand", "0.4 0 0", "0 1 0",
                  R"(lower="-2.5" upper="2.5" effort="10" velocity="1")") +
         (disable_base_hand ? "  <disable_collisions link1=\"base\" link2=\"hand\"/>\n" : "") +
         "</robot>\n";
}

}  // namespace jig::test
