#pragma once
// The demo character, sample content built in code so that no file is needed: a humanoid of
// 22 joints (1.8 units tall, standing on y = 0, facing +Z) with one skinned mesh of capsules
// whose weights blend smoothly across every joint, and three looping clips:
//   "walk" (1 s, in place), "idle" (2 s, breathing and looking around), "wave" (1.5 s, right
//   arm raised and waving: mask it onto the upper body over "walk").
// "walk" carries two step float tracks, left_foot_contact and right_foot_contact, whose
// rising edges are footsteps.
// Not part of the runtime: sinew::demo is shared by the samples, tests, benchmarks and the
// consumer game.
#include <sinew/animation/model.hpp>
#include <sinew/animation/root_motion.hpp>

#include <vector>

namespace sinew::demo {

animation::Model make_character();

// The root motion "walk" would have if it moved: straight ahead (+Z) by the distance a planted
// foot slides back in one loop, so the feet stay put on the ground.
animation::MotionTrack make_walk_motion();

// Joints of the upper body (spine and above, arms, head) of the demo character, for masks.
std::vector<float> upper_body_mask(const animation::Skeleton& skeleton);

}  // namespace sinew::demo
