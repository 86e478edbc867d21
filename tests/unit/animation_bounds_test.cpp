// Boxes: an affine transform of a box, the per-frame box of a skinned mesh (every skinned vertex
// inside it, for clip poses and for arbitrary palettes), and which meshes enclose a volume.
#include <sinew/animation/bounds.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/model.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/animation/skinning.hpp>
#include <sinew/demo/character.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <span>
#include <vector>

#include "../worst.hpp"

using namespace sinew::animation;

namespace {

bool inside(const Aabb& box, glm::vec3 p, float slack) {
    return glm::all(glm::greaterThanEqual(p, box.min - slack)) && glm::all(glm::lessThanEqual(p, box.max + slack));
}

glm::mat4 random_affine(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    glm::mat4 m(1.0f);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) m[c][r] = u(rng) * 2.0f;  // rotation, scale and shear
    m[3] = glm::vec4(u(rng) * 5.0f, u(rng) * 5.0f, u(rng) * 5.0f, 1.0f);
    return m;
}

// Linear blend skinning of the mesh's positions on the CPU, the reference the GPU matches.
bool skin(const SkinnedMesh& mesh, std::span<const glm::mat4> palette, std::span<glm::vec3> out) {
    SkinningJob job;
    job.palette = palette;
    job.joint_slots = mesh.joint_slots;
    job.weights = mesh.weights;
    job.positions = mesh.positions;
    job.out_positions = out;
    return job.run();
}

TEST(Bounds, AddGrowsFromEmpty) {
    Aabb box;
    EXPECT_TRUE(box.empty());
    box.add(glm::vec3(1, 2, 3));
    EXPECT_FALSE(box.empty());
    EXPECT_EQ(box.min, glm::vec3(1, 2, 3));
    box.add(Aabb{});  // an empty box adds nothing
    box.add(Aabb{{-1, 5, 0}, {0, 6, 1}});
    EXPECT_EQ(box.min, glm::vec3(-1, 2, 0));
    EXPECT_EQ(box.max, glm::vec3(1, 6, 3));
}

TEST(Bounds, TransformIsTheTightBoxOfTheTransformedCorners) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    for (int trial = 0; trial < 200; ++trial) {
        const glm::mat4 m = random_affine(rng);
        glm::vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
        const Aabb box{glm::min(a, b), glm::max(a, b)};
        Aabb expected;
        for (const glm::vec3& c : box.corners()) expected.add(glm::vec3(m * glm::vec4(c, 1.0f)));
        const Aabb got = transform(to_rows(m), box);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(got.min[k], expected.min[k], 1e-4f);
            EXPECT_NEAR(got.max[k], expected.max[k], 1e-4f);
        }
    }
    EXPECT_TRUE(transform(to_rows(glm::mat4(1.0f)), Aabb{}).empty());
}

// Poses the demo character's clips on the CPU (linear blend skinning, the GPU path's method):
// every skinned vertex lies in skinned_bounds, and the box is close to the vertices' own box.
TEST(Bounds, SkinnedBoundsHoldTheDemoCharacterInEveryPose) {
    const Model model = sinew::demo::make_character();
    ASSERT_FALSE(model.clips.empty());
    const SkinnedMesh& mesh = model.meshes.at(0);
    const std::vector<Aabb> slots = slot_bounds(mesh);
    ASSERT_EQ(slots.size(), mesh.joints.size());
    std::vector<glm::mat4> models(model.skeleton.size()), palette(mesh.joints.size());
    std::vector<AffineRows> rows(mesh.joints.size());
    std::vector<glm::vec3> skinned(mesh.vertex_count());
    float worst_growth = 0.0f;
    for (const Clip& clip : model.clips) {
        SamplingContext context(clip);
        Pose locals(model.skeleton);
        for (int k = 0; k < 12; ++k) {
            SamplingJob sampling{&clip, clip.duration() * float(k) / 12.0f, Wrap::loop, &context, model.skeleton.rest(), locals};
            ASSERT_TRUE(sampling.run());
            ASSERT_TRUE((LocalToModelJob{&model.skeleton, locals, models}.run()));
            ASSERT_TRUE((PaletteJob{models, mesh.joints, mesh.inverse_bind, palette, rows, {}}.run()));
            ASSERT_TRUE(skin(mesh, palette, skinned));
            const Aabb box = skinned_bounds(slots, rows);
            Aabb tight;
            for (const glm::vec3& p : skinned) {
                ASSERT_TRUE(inside(box, p, 1e-5f)) << clip.name() << " " << k;
                tight.add(p);
            }
            worst_growth = sinew::test::worse(worst_growth, glm::length(box.max - box.min) / glm::length(tight.max - tight.min));
        }
    }
    // Each slot's box turns with its joint, so the union is a little looser than the vertices.
    EXPECT_LT(worst_growth, 1.1f);
    std::printf("skinned box diagonal / vertices' box diagonal: worst %.3f\n", double(worst_growth));
}

// Any palette, sheared and scaled, and weights spread over four slots: still conservative.
TEST(Bounds, SkinnedBoundsHoldForArbitraryPalettes) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    SkinnedMesh mesh;
    const int slot_count = 6;
    mesh.joints.resize(slot_count);
    for (int v = 0; v < 500; ++v) {
        mesh.positions.push_back({u(rng), u(rng), u(rng)});
        glm::vec4 w(std::abs(u(rng)), std::abs(u(rng)), std::abs(u(rng)), std::abs(u(rng)));
        w /= (w.x + w.y + w.z + w.w);
        mesh.weights.push_back(w);
        mesh.joint_slots.push_back(glm::u16vec4(rng() % slot_count, rng() % slot_count, rng() % slot_count, rng() % slot_count));
    }
    const std::vector<Aabb> slots = slot_bounds(mesh);
    std::vector<glm::mat4> palette(slot_count);
    std::vector<AffineRows> rows(slot_count);
    std::vector<glm::vec3> skinned(mesh.positions.size());
    for (int trial = 0; trial < 50; ++trial) {
        for (int s = 0; s < slot_count; ++s) rows[std::size_t(s)] = to_rows(palette[std::size_t(s)] = random_affine(rng));
        ASSERT_TRUE(skin(mesh, palette, skinned));
        const Aabb box = skinned_bounds(slots, rows);
        for (const glm::vec3& p : skinned) ASSERT_TRUE(inside(box, p, 1e-4f)) << trial;
    }
    // A slot no vertex uses has an empty box and adds nothing.
    mesh.joints.resize(slot_count + 1);
    EXPECT_TRUE(slot_bounds(mesh).back().empty());
}

// A mesh with wide influences (8 a vertex, as an import with max_influences 8 keeps them) is
// skinned on the CPU over all of them: its box must hold them, not only the 4 largest.
TEST(Bounds, SkinnedBoundsHoldWideInfluences) {
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    SkinnedMesh mesh;
    const int slot_count = 16, k = 8;
    mesh.joints.resize(slot_count);
    mesh.wide_influences = k;
    for (int v = 0; v < 500; ++v) {
        mesh.positions.push_back({u(rng), u(rng), u(rng)});
        // Weights largest first, the smaller four with a fifth of the whole; the first four
        // slots from the low half, the rest from the high half, so the high slots move only
        // the vertices through their wide influences.
        float w[k], total = 0.0f;
        for (int i = 0; i < k; ++i) total += w[i] = (i < 4 ? 4.0f : 1.0f) * (1.0f + 0.1f * float(k - i));
        glm::u16vec4 first;
        glm::vec4 first_w;
        for (int i = 0; i < k; ++i) {
            const std::uint16_t slot = std::uint16_t(i < 4 ? rng() % 8 : 8 + rng() % 8);
            mesh.wide_joint_slots.push_back(slot);
            mesh.wide_weights.push_back(w[i] / total);
            if (i < 4) first[i] = slot, first_w[i] = w[i];
        }
        mesh.joint_slots.push_back(first);
        mesh.weights.push_back(first_w / (first_w.x + first_w.y + first_w.z + first_w.w));
    }
    const std::vector<Aabb> slots = slot_bounds(mesh);
    std::vector<glm::mat4> palette(slot_count);
    std::vector<AffineRows> rows(slot_count);
    std::vector<glm::vec3> skinned(mesh.positions.size());
    for (int trial = 0; trial < 50; ++trial) {
        for (int s = 0; s < slot_count; ++s) {
            // The high half far away: a vertex a fifth weighted there lands well outside the
            // low half's boxes.
            glm::mat4 m = random_affine(rng);
            if (s >= 8) m[3] += glm::vec4(40.0f, -30.0f, 20.0f, 0.0f);
            rows[std::size_t(s)] = to_rows(palette[std::size_t(s)] = m);
        }
        SkinningJob job;
        job.palette = palette;
        job.streams.vertex_count = mesh.positions.size();
        job.streams.influences = k;
        job.streams.joint_slots = mesh.wide_joint_slots.data();
        job.streams.weights = mesh.wide_weights.data();
        job.streams.positions = &mesh.positions[0].x;
        job.streams.out_positions = &skinned[0].x;
        ASSERT_TRUE(job.run());
        const Aabb box = skinned_bounds(slots, rows);
        for (const glm::vec3& p : skinned) ASSERT_TRUE(inside(box, p, 1e-4f)) << trial;
    }
}

// Dual quaternions: a blended vertex swings out of the linear box (the candy wrapper keeps its
// radius where linear blend pinches it), so skinned_bounds grows the DQ box. Random rigid motions
// turning up to 180 degrees apart, two influences a vertex: every DQ-skinned vertex inside,
// where the linear box of the same palette leaves some out.
TEST(Bounds, DualQuaternionBoundsHoldTwoInfluenceBlends) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    SkinnedMesh mesh;
    const int slot_count = 4;
    mesh.joints.resize(slot_count);
    for (int v = 0; v < 2000; ++v) {
        mesh.positions.push_back({u(rng), u(rng), u(rng)});
        const float w = 0.5f + 0.5f * u(rng);
        const auto a = std::uint16_t(rng() % slot_count), b = std::uint16_t((a + 1 + rng() % (slot_count - 1)) % slot_count);
        mesh.joint_slots.push_back({a, b, 0, 0});
        mesh.weights.push_back({w, 1.0f - w, 0.0f, 0.0f});
    }
    const std::vector<Aabb> slots = slot_bounds(mesh);
    std::vector<DualQuat> dqs(slot_count);
    std::vector<AffineRows> rows(slot_count), linear_rows(slot_count);
    std::vector<glm::vec3> skinned(mesh.positions.size());
    int outside_linear = 0;
    for (int trial = 0; trial < 50; ++trial) {
        for (int s = 0; s < slot_count; ++s) {
            const glm::mat4 m = glm::translate(glm::mat4(1.0f), {u(rng), u(rng), u(rng)}) *
                                glm::mat4_cast(glm::angleAxis(3.14159f * u(rng), glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + 0.01f)));
            dqs[std::size_t(s)] = to_dual_quaternion(m);
            rows[std::size_t(s)] = to_rows(dqs[std::size_t(s)]);
            linear_rows[std::size_t(s)] = to_rows(m);
        }
        SkinningJob job;
        job.method = SkinningMethod::dual_quaternion;
        job.dual_quaternions = dqs;
        job.joint_slots = mesh.joint_slots;
        job.weights = mesh.weights;
        job.positions = mesh.positions;
        job.out_positions = skinned;
        ASSERT_TRUE(job.run());
        const Aabb box = skinned_bounds(slots, rows, SkinningMethod::dual_quaternion);
        const Aabb linear_box = skinned_bounds(slots, linear_rows);
        for (const glm::vec3& p : skinned) {
            ASSERT_TRUE(inside(box, p, 1e-4f)) << trial;
            outside_linear += !inside(linear_box, p, 1e-4f);
        }
    }
    EXPECT_GT(outside_linear, 0) << "the linear box would have held every DQ vertex: the test proves nothing";
}

// A unit cube as 8 shared corners (bit 0: x, bit 1: y, bit 2: z), or 24 with each face's own
// copies (as a mesh with per-face normals has), counter-clockwise seen from outside.
std::vector<glm::vec3> cube_corners() {
    std::vector<glm::vec3> p;
    for (int i = 0; i < 8; ++i) p.push_back({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
    return p;
}

std::vector<std::uint32_t> cube_faces() {
    // Each face as a quad a b c d, counter-clockwise from outside.
    const std::uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    std::vector<std::uint32_t> indices;
    for (const auto& q : quads) indices.insert(indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    return indices;
}

TEST(Bounds, ACubeEnclosesAVolumeWithSharedOrSplitCorners) {
    const auto p = cube_corners();
    const auto indices = cube_faces();
    EXPECT_TRUE(encloses_volume(p, indices));
    // Per-face copies of the corners weld back together.
    std::vector<glm::vec3> split;
    std::vector<std::uint32_t> split_indices;
    for (std::uint32_t i : indices) {
        split_indices.push_back(std::uint32_t(split.size()));
        split.push_back(p[i]);
    }
    EXPECT_TRUE(encloses_volume(split, split_indices));
    // A zero-area triangle (two corners the same) changes nothing.
    auto with_degenerate = indices;
    with_degenerate.insert(with_degenerate.end(), {0, 0, 5});
    EXPECT_TRUE(encloses_volume(p, with_degenerate));
}

TEST(Bounds, OpenInsideOutAndBrokenMeshesDoNot) {
    const auto p = cube_corners();
    const auto indices = cube_faces();
    auto open = indices;
    open.resize(open.size() - 6);  // one face missing
    EXPECT_FALSE(encloses_volume(p, open));
    auto flipped = indices;
    for (std::size_t t = 0; t < flipped.size(); t += 3) std::swap(flipped[t + 1], flipped[t + 2]);
    EXPECT_FALSE(encloses_volume(p, flipped)) << "inside out";
    auto one_flipped = indices;
    std::swap(one_flipped[1], one_flipped[2]);
    EXPECT_FALSE(encloses_volume(p, one_flipped)) << "inconsistent winding";
    // Two cubes, one of them inside out: the edges balance, the second piece's volume is negative.
    auto two = p;
    for (const glm::vec3& q : p) two.push_back(q + glm::vec3(3, 0, 0));
    auto pieces = indices;
    for (std::size_t t = 0; t < flipped.size(); ++t) pieces.push_back(flipped[t] + 8);
    EXPECT_FALSE(encloses_volume(two, pieces));
    const std::vector<glm::vec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}};
    EXPECT_FALSE(encloses_volume(quad, std::vector<std::uint32_t>{0, 2, 1, 0, 3, 2})) << "a plane";
    auto out_of_range = indices;
    out_of_range[4] = 99;
    EXPECT_FALSE(encloses_volume(p, out_of_range));
    EXPECT_FALSE(encloses_volume(p, {}));
    EXPECT_FALSE(encloses_volume(p, std::vector<std::uint32_t>{0, 1}));  // not whole triangles
}

// The demo character's capsules are closed and meet along their joint rings.
TEST(Bounds, TheDemoCharacterEnclosesAVolume) {
    const Model model = sinew::demo::make_character();
    for (const SkinnedMesh& mesh : model.meshes) EXPECT_TRUE(encloses_volume(mesh.positions, mesh.indices)) << mesh.name;
}

}  // namespace
