#pragma once
// The demo character, sample content built in code so that no file is needed: a humanoid of
// 22 joints (1.8 units tall, standing on y = 0, facing +Z) with one skinned mesh of capsules
// whose weights blend smoothly across every joint, and three looping clips:
//   "walk" (1 s, in place), "idle" (2 s, breathing and looking around), "wave" (1.5 s, right
//   arm raised and waving: mask it onto the upper body over "walk").
// Not part of the runtime: sinew::demo is shared by the samples, tests, benchmarks and the
// consumer game.
#include <sinew/animation/model.hpp>

#include <vector>

namespace sinew::demo {

animation::Model make_character();

// Joints of the upper body (spine and above, arms, head) of the demo character, for masks.
std::vector<float> upper_body_mask(const animation::Skeleton& skeleton);

}  // namespace sinew::demo
