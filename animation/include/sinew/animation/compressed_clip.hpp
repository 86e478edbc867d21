#pragma once
// The runtime clip: an immutable, quantized copy of a Clip built against a skeleton with a
// measured error bound. Clip stays the editable form (what importers and code build, and what
// every exact path samples); compress_clip() makes a CompressedClip from it, and SamplingJob
// samples either (SamplingJob::compressed).
//
// Format (docs/DESIGN.md, "Runtime clips"): per track, either nothing (the rest value), one
// constant value, floats (lossless, and cubic tracks), or quantized keys. A segmented track
// keeps every key, cut into segments of 16 keys of its time array: each segment has its own
// range (min and extent per component, 8 bits each, in 255ths of the track's extent) and its
// own bit count, 0..19 per component (0: the segment's min throughout), chosen per segment as
// the fewest that keep the segment's share of the error budget. A key-reduced track (a subset
// of its keys kept, marked in a bit per key plus a 32-bit running count per 64 keys) is one
// range over the whole track at one bit count, 1..19. Rotations store 3 components on the
// hemisphere where the fourth is >= 0 and rebuild it as sqrt(1 - the others' squares): w,
// except in a segment near a half turn (w near 0, where that loses precision), which rebuilds
// the component largest throughout it instead. Key times are the source clip's time arrays, shared as there
// (equal arrays once).
//
// Error metric: virtual vertices at `vertex_distance` from every joint (along its three axes
// and their opposites, scaled with the joint as skin would be), in model space, so an error
// of a joint moves the vertices of every joint below it. The error of a clip is the largest
// distance between a vertex posed by the source and by the compressed clip, over every joint
// and every sample time (each key time of the source and the midpoint between consecutive
// key times).
#include <sinew/animation/clip.hpp>
#include <sinew/animation/skeleton.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sinew::animation {

struct JointTolerance {
    std::string joint;  // a joint name of the skeleton
    float tolerance;    // for this joint's vertices, as a fraction of the bind-pose height
};

struct CompressionSettings {
    // The largest error allowed at a virtual vertex, as a fraction of the skeleton's bind-pose
    // height (bind_pose_height): 5.6e-5 is 0.01 cm on a 1.8 m character.
    float tolerance = 5.6e-5f;
    // The virtual vertices' distance from their joint, as a fraction of the height (3 cm on
    // 1.8 m).
    float vertex_distance = 1.7e-2f;
    // Tighter or looser tolerances for some joints' vertices (a hand, a face joint).
    std::vector<JointTolerance> joint_tolerances;
    // Drop keys that linear interpolation between their neighbours reproduces within the
    // tolerance.
    bool reduce_keys = false;
    // Keep every key as float: samples as the source clip does (tolerance is not used).
    bool lossless = false;
};

// One track of a CompressedClip (joint-major, T, R, S per joint, as in Clip).
struct CompressedTrack {
    enum Format : std::uint8_t {
        rest = 0,       // no keys: the joint's rest value
        constant = 1,   // one value in values()
        quantized = 2,  // key-reduced: `bits` bits per component of the kept keys in packed(); min and step
                        // per component in values()
        raw = 3,        // float values in values() (3x per key for cubic, as in Clip)
        segmented = 4,  // every key, in segments of segment_keys; min and extent / 255 per component in values()
    };
    std::uint32_t first_time = 0;  // into times(): the source's time array for this track
    std::uint32_t frames = 0;      // keys of that array
    std::uint32_t values = 0;      // into values()
    std::uint32_t data = 0;        // quantized: key 0's first bit in packed(); segmented: first segment in
                                   // segments()
    std::uint32_t index = 0;       // quantized: first word in keep_words() / keep_ranks(); segmented: first
                                   // entry in segment_offsets()
    Format format = rest;
    std::uint8_t bits = 0;         // quantized: 1..19 per component
    Interpolation interpolation = Interpolation::linear;
};

class CompressedClip {
public:
    CompressedClip() = default;

    // Keys per segment of a segmented track (the last segment may hold fewer).
    static constexpr std::uint32_t segment_keys = 16;

    const std::string& name() const { return name_; }
    float duration() const { return duration_; }
    std::size_t joint_count() const { return tracks_.size() / 3; }
    std::size_t track_count() const { return tracks_.size(); }
    // What it was built with: the height, and the absolute tolerance and vertex distance
    // (model units) of the settings (joint overrides not shown).
    float height() const { return height_; }
    float tolerance() const { return tolerance_; }
    float vertex_distance() const { return vertex_distance_; }
    bool lossless() const { return lossless_; }

    // Everything it holds: track headers, times, values, packed keys, key masks, segment
    // records and offsets, group entries.
    std::size_t bytes() const;
    // Keys stored (after reduction; a constant track counts one).
    std::size_t stored_keys() const;

    // Raw access for the sampler.
    std::span<const CompressedTrack> tracks() const { return tracks_; }
    std::span<const float> times() const { return times_; }
    std::span<const float> values() const { return values_; }
    std::span<const std::uint8_t> packed() const { return packed_; }  // 8 bytes of padding at the end
    std::span<const std::uint64_t> keep_words() const { return keep_words_; }
    std::span<const std::uint32_t> keep_ranks() const { return keep_ranks_; }
    // Segmented tracks: per segment 8 bytes, its range (min x, y, z in 255ths of the track's
    // extent above the track's min), its code (bits per component, 0..19, and in the top bits
    // which rotation component it rebuilds), its extent x, y, z (255ths), and where its keys
    // start among its group of 8 segments (the bits of those before it: a full segment is
    // 6 bytes per bit); and per 8 segments the byte in packed() where the first starts.
    std::span<const std::uint8_t> segments() const { return segments_; }
    std::span<const std::uint32_t> segment_offsets() const { return segment_offsets_; }
    // Per 4 joints (the last 1 to 3 have none): general_group, or the sampler's lanes path,
    // where every track is segmented and linear on one time array, constant, or at rest: the
    // first timed track, or track_count() when none is.
    static constexpr std::uint32_t general_group = ~0u;
    std::span<const std::uint32_t> groups() const { return groups_; }
    // Per group: 1 when it is on the lanes path with all 12 tracks segmented (a character's
    // usual case), so the sampler interpolates them without reading a track header.
    std::span<const std::uint8_t> full_groups() const { return full_groups_; }

private:
    friend class ClipCompressor;
    std::string name_;
    float duration_ = 0.0f;
    float height_ = 0.0f, tolerance_ = 0.0f, vertex_distance_ = 0.0f;
    bool lossless_ = false;
    std::vector<CompressedTrack> tracks_;
    std::vector<float> times_;
    std::vector<float> values_;
    std::vector<std::uint8_t> packed_;
    std::vector<std::uint64_t> keep_words_;
    std::vector<std::uint32_t> keep_ranks_;
    std::vector<std::uint8_t> segments_;
    std::vector<std::uint32_t> segment_offsets_;
    std::vector<std::uint32_t> groups_;
    std::vector<std::uint8_t> full_groups_;
};

// The height the tolerances are fractions of: the largest extent of the joints' bind-pose
// (rest) positions in model space; 1 when the joints all sit at one point. Throws sinew::Error
// when the rest pose is not finite.
float bind_pose_height(const Skeleton& skeleton);

// The builder. Throws sinew::Error (naming the clip) when the tolerance or vertex distance is
// zero, negative or not finite, a joint tolerance names no joint of the skeleton, the clip has
// a non-finite key, the clip and skeleton differ in joint count, or the quantized keys would
// pass 512 MiB (the runtime clip's offsets into them are 32-bit bit counts). The result's error
// (measure_clip_error) is within the tolerance of every joint: the builder measures it and
// spends more bits (or floats) in the segments where it is not.
CompressedClip compress_clip(const Clip& clip, const Skeleton& skeleton, const CompressionSettings& settings = {});

struct ClipError {
    float max = 0.0f;           // model units
    float p99 = 0.0f;           // 99th percentile of each sample time's largest error
    float worst_time = 0.0f;    // where max is
    std::int32_t worst_joint = -1;
    std::size_t samples = 0;    // sample times
    std::vector<float> joint_max;  // per joint, the largest error of its vertices
};

// The error of `compressed` against the clip it was built from (same skeleton), with the
// vertex distance it was built with. Allocates.
ClipError measure_clip_error(const Clip& source, const CompressedClip& compressed, const Skeleton& skeleton);

}  // namespace sinew::animation
