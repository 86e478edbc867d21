#pragma once
// Sampling a clip at a time into a local pose.
#include <sinew/animation/clip.hpp>
#include <sinew/animation/transform.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace sinew::animation {

class CompressedClip;

enum class Wrap : std::uint8_t {
    loop,   // time is taken modulo the duration (negative times wrap too)
    clamp,  // time is clamped to [0, duration]
};

namespace detail {
// Runtime clips, per group of 4 joints on the sampler's lanes path: the two keys held decoded
// (read every frame) and, apart from them, the segment they come from, unpacked (read only
// when a key is decoded). sampling.cpp fills them.
struct DecodedKeys {
    // 2 keys x (4 translations x, y, z, 4 rotations in lanes x, y, z, w, 4 scales x, y, z);
    // the last scale's 4-float load reads a float of `tail`
    alignas(16) float keys[2][40];
    float tail[4];
    std::uint32_t held;    // 2 x key + which of keys[] holds it; ~0u: none
    std::uint32_t cursor;  // the group's key in its time array last time (in a line read anyway)
};
struct DecodedSegment {
    // Per track (3 x joint + channel): its segment's min x, y, z and step x, y, z; read with
    // 4-float loads, the last of which reads a float of first_bit.
    float lanes[12][6];
    std::uint64_t first_bit[3][4];   // per channel and joint: the segment's first key in packed()
    std::uint32_t bits[3][4];        // per channel and joint; 0 for a track that is not segmented
    std::uint8_t rebuilt[4];         // per joint: the rotation segment's rebuilt component
    std::uint32_t segment;  // the segment lanes[] holds; ~0u: none
};
}  // namespace detail

// Per-playback state: the key each track was at last time. With it, playing forward costs
// O(1) per track; a jump backwards or far ahead falls back to a binary search. For a runtime
// clip it also keeps, per 4 joints sampled together, the two keys around the last time
// decoded: a frame between the same keys decodes nothing and a step to the next key decodes
// one key, not two (about 0.8 KiB per 4 joints), so a clip rebuilt in place (even at the same
// address) needs bind() again. One context per playing clip per character. Allocates only in
// bind()/constructor.
class SamplingContext {
public:
    SamplingContext() = default;
    explicit SamplingContext(const Clip& clip) { bind(clip); }
    explicit SamplingContext(const CompressedClip& clip) { bind(clip); }
    void bind(const Clip& clip);  // sizes for the clip and forgets all cursors
    void bind(const CompressedClip& clip);
    void reset();                 // forgets all cursors, keeps the size

    // The clip it is bound to (one of the two, or neither).
    const Clip* clip() const { return clip_; }
    const CompressedClip* compressed() const { return compressed_; }
    std::span<std::uint32_t> cursors() { return cursors_; }

private:
    friend struct SamplingJob;
    const Clip* clip_ = nullptr;
    const CompressedClip* compressed_ = nullptr;
    std::vector<std::uint32_t> cursors_;
    std::vector<detail::DecodedKeys> keys_;
    std::vector<detail::DecodedSegment> segments_;
};

// Wraps a time in seconds onto [0, duration] the way SamplingJob does.
float wrap_time(float seconds, float duration, Wrap wrap);

// Samples `clip` (or `compressed`: exactly one of the two is set) at `time` seconds. Joints
// whose track has no keys take the component from `rest` (usually Skeleton::rest(), or
// identity transforms for an additive clip).
// Clamped at both ends of each track: before the first key its value, after the last key its.
// `output` may be `rest` itself (sampling in place). No allocation, no throw.
struct SamplingJob {
    const Clip* clip = nullptr;
    float time = 0.0f;
    Wrap wrap = Wrap::loop;
    SamplingContext* context = nullptr;       // bound to `clip`
    std::span<const Transform> rest;          // clip->joint_count() entries
    std::span<Transform> output;              // clip->joint_count() entries
    const CompressedClip* compressed = nullptr;  // the runtime clip to sample instead of `clip`

    bool validate() const;
    bool run() const;  // false (output untouched) when validate() fails
};

// Shortest-path slerp. Up to a 100 degree turn it is a polynomial without trigonometry
// (Eberly's form, error about 2e-7 per component); beyond, acos and sin. Unit inputs.
glm::quat slerp_shortest(const glm::quat& a, const glm::quat& b, float t);

}  // namespace sinew::animation
