// The importer on real files from assimp-testmodels, against a second, independent evaluator
// that reads Assimp's scene graph directly (its own key search, Assimp's own slerp and
// matrices), and on bad input.
#include <sinew/animation/bounds.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/pose.hpp>
#include <sinew/animation/sampling.hpp>
#include <sinew/import/load.hpp>

#include <epoxy/gl.h>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "../worst.hpp"

using namespace sinew;

namespace {

const std::string models = SINEW_ASSIMP_MODELS;

std::string out_dir() {
    std::filesystem::create_directories(SINEW_TEST_OUT);
    return SINEW_TEST_OUT;
}

// ---- The reference: DESIGN.md's world-space semantics written straight on aiScene. ----

struct Reference {
    Assimp::Importer importer;
    const aiScene* scene = nullptr;

    explicit Reference(const std::string& path, unsigned max_palette = 64, int max_influences = 4) {
        // The same Assimp steps as the importer, so both see the same vertices in the same
        // order; everything after ReadFile is independent of sinew's code.
        importer.SetPropertyInteger(AI_CONFIG_PP_LBW_MAX_WEIGHTS, max_influences);
        importer.SetPropertyInteger(AI_CONFIG_PP_SBBC_MAX_BONES,
                                    int(std::max(max_palette - 1, 3u * unsigned(std::max(4, max_influences)))));
        importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
        scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_LimitBoneWeights |
                                            aiProcess_GenSmoothNormals | aiProcess_SplitByBoneCount |
                                            aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                            aiProcess_ValidateDataStructure);
    }

    static const aiNodeAnim* channel_for(const aiAnimation* anim, const aiNode* node, const aiNode* root) {
        if (!anim) return nullptr;
        // A channel names a node; the first node of that name in the tree is the one it moves.
        if (root->FindNode(node->mName) != node) return nullptr;
        for (unsigned c = 0; c < anim->mNumChannels; ++c)
            if (anim->mChannels[c]->mNodeName == node->mName) return anim->mChannels[c];
        return nullptr;
    }

    template <class Key>
    static std::pair<unsigned, double> find(const Key* keys, unsigned n, double ticks) {
        // Linear search from the first key, clamped at both ends.
        if (ticks <= keys[0].mTime) return {0, 0.0};
        if (ticks >= keys[n - 1].mTime) return {n - 1, 0.0};
        unsigned k = 0;
        while (k + 1 < n && keys[k + 1].mTime <= ticks) ++k;
        double span = keys[k + 1].mTime - keys[k].mTime;
        return {k, span > 0 ? (ticks - keys[k].mTime) / span : 0.0};
    }

    static aiMatrix4x4 local(const aiNode* node, const aiNodeAnim* ch, double ticks) {
        if (!ch) return node->mTransformation;
        aiVector3D scaling, position;
        aiQuaternion rotation;
        node->mTransformation.Decompose(scaling, rotation, position);
        if (ch->mNumPositionKeys) {
            auto [k, f] = find(ch->mPositionKeys, ch->mNumPositionKeys, ticks);
            position = ch->mPositionKeys[k].mValue;
            if (f > 0) position += (ch->mPositionKeys[k + 1].mValue - position) * ai_real(f);
        }
        if (ch->mNumRotationKeys) {
            auto [k, f] = find(ch->mRotationKeys, ch->mNumRotationKeys, ticks);
            aiQuaternion a = ch->mRotationKeys[k].mValue;
            a.Normalize();
            rotation = a;
            if (f > 0) {
                aiQuaternion b = ch->mRotationKeys[k + 1].mValue;
                b.Normalize();
                aiQuaternion::Interpolate(rotation, a, b, ai_real(f));  // shortest path
                rotation.Normalize();
            }
        }
        if (ch->mNumScalingKeys) {
            auto [k, f] = find(ch->mScalingKeys, ch->mNumScalingKeys, ticks);
            scaling = ch->mScalingKeys[k].mValue;
            if (f > 0) scaling += (ch->mScalingKeys[k + 1].mValue - scaling) * ai_real(f);
        }
        return aiMatrix4x4(scaling, rotation, position);
    }

    static aiMatrix4x4 global(const aiNode* node, const aiAnimation* anim, double ticks, const aiNode* root) {
        aiMatrix4x4 m = local(node, channel_for(anim, node, root), ticks);
        for (const aiNode* p = node->mParent; p; p = p->mParent) m = local(p, channel_for(anim, p, root), ticks) * m;
        return m;
    }

    // World-space positions of every (node, mesh) pair in preorder: what pose_model returns.
    std::vector<std::vector<aiVector3D>> pose(int clip, double seconds) const {
        const aiAnimation* anim = clip >= 0 ? scene->mAnimations[clip] : nullptr;
        double ticks = 0.0;
        if (anim) {
            double tps = anim->mTicksPerSecond != 0 ? anim->mTicksPerSecond : 25.0;
            ticks = anim->mDuration > 0 ? std::fmod(seconds * tps, anim->mDuration) : 0.0;
            if (ticks < 0) ticks += anim->mDuration;
        }
        const aiNode* root = scene->mRootNode;
        std::vector<std::vector<aiVector3D>> out;
        std::vector<const aiNode*> stack{root};
        while (!stack.empty()) {
            const aiNode* node = stack.back();
            stack.pop_back();
            for (unsigned c = node->mNumChildren; c-- > 0;) stack.push_back(node->mChildren[c]);
            aiMatrix4x4 node_global = global(node, anim, ticks, root);
            for (unsigned i = 0; i < node->mNumMeshes; ++i) {
                const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
                if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
                std::vector<aiVector3D> sum(mesh->mNumVertices, aiVector3D(0, 0, 0));
                std::vector<float> total(mesh->mNumVertices, 0.0f);
                for (unsigned b = 0; b < mesh->mNumBones; ++b) {
                    const aiBone* bone = mesh->mBones[b];
                    const aiNode* bone_node = root->FindNode(bone->mName);
                    // A bone without a node keeps its bind pose: it follows the mesh's node.
                    aiMatrix4x4 joint = bone_node ? global(bone_node, anim, ticks, root) * bone->mOffsetMatrix
                                                  : node_global;
                    for (unsigned w = 0; w < bone->mNumWeights; ++w) {
                        const aiVertexWeight& vw = bone->mWeights[w];
                        sum[vw.mVertexId] += (joint * mesh->mVertices[vw.mVertexId]) * vw.mWeight;
                        total[vw.mVertexId] += vw.mWeight;
                    }
                }
                for (unsigned v = 0; v < mesh->mNumVertices; ++v)
                    sum[v] = total[v] > 0 ? sum[v] / total[v] : node_global * mesh->mVertices[v];
                out.push_back(std::move(sum));
            }
        }
        return out;
    }
};

double diagonal(const std::vector<std::vector<aiVector3D>>& meshes) {
    aiVector3D lo(1e30f, 1e30f, 1e30f), hi(-1e30f, -1e30f, -1e30f);
    for (auto& m : meshes)
        for (auto& p : m) {
            lo = aiVector3D(std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z));
            hi = aiVector3D(std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z));
        }
    return (hi - lo).Length();
}

// Skins with sinew at several times of every clip and compares with the reference.
void check_against_reference(const std::string& path, unsigned max_palette = 64, int max_influences = 4) {
    import::Options options;
    options.max_palette_joints = max_palette;
    options.max_influences = max_influences;
    const animation::Model model = import::load(path, options);
    Reference reference(path, max_palette, max_influences);
    ASSERT_NE(reference.scene, nullptr) << path;
    const double diag = diagonal(reference.pose(-1, 0.0));
    ASSERT_GT(diag, 0.0);
    const double tolerance = 1e-4 * diag;
    int clips = int(model.clips.size());
    ASSERT_EQ(clips, int(reference.scene->mNumAnimations));
    for (int clip = clips ? 0 : -1; clip < std::max(clips, 0); ++clip) {
        const double duration = clip >= 0 ? model.clips[clip].duration() : 0.0;
        for (double f : {0.0, 0.137, 0.25, 0.5, 0.618, 0.77, 0.93, 1.31, 2.47}) {
            const double t = f * std::max(duration, 1.0);
            const auto mine = animation::pose_model(model, clip, float(t));
            const auto theirs = reference.pose(clip, t);
            ASSERT_EQ(mine.size(), theirs.size()) << path;
            double worst = 0.0;
            for (std::size_t m = 0; m < mine.size(); ++m) {
                ASSERT_EQ(mine[m].positions.size(), theirs[m].size());
                for (std::size_t v = 0; v < theirs[m].size(); ++v) {
                    const glm::vec3& a = mine[m].positions[v];
                    aiVector3D d = aiVector3D(a.x, a.y, a.z) - theirs[m][v];
                    worst = sinew::test::worse(worst, double(d.Length()));
                }
            }
            EXPECT_LE(worst, tolerance) << path << " clip " << clip << " t " << t << " s (diagonal " << diag << ")";
        }
    }
}

std::string base64(const std::vector<unsigned char>& data) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < data.size(); i += 3) {
        unsigned v = unsigned(data[i]) << 16;
        if (i + 1 < data.size()) v |= unsigned(data[i + 1]) << 8;
        if (i + 2 < data.size()) v |= data[i + 2];
        out += digits[(v >> 18) & 63];
        out += digits[(v >> 12) & 63];
        out += i + 1 < data.size() ? digits[(v >> 6) & 63] : '=';
        out += i + 2 < data.size() ? digits[v & 63] : '=';
    }
    return out;
}

// A one-triangle glTF whose node has a translation animation with the given keys.
std::string write_animated_triangle(const std::string& name, const std::vector<float>& times,
                                    const std::vector<float>& xyz) {
    std::vector<float> floats{0, 0, 0, 1, 0, 0, 0, 1, 0};
    floats.insert(floats.end(), times.begin(), times.end());
    floats.insert(floats.end(), xyz.begin(), xyz.end());
    std::vector<unsigned char> bytes(floats.size() * 4);
    std::memcpy(bytes.data(), floats.data(), bytes.size());
    const std::size_t n = times.size();
    std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
 "nodes":[{"name":"mover","mesh":0}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
 "animations":[{"name":"slide","channels":[{"sampler":0,"target":{"node":0,"path":"translation"}}],
   "samplers":[{"input":1,"output":2,"interpolation":"LINEAR"}]}],
 "buffers":[{"byteLength":)" + std::to_string(bytes.size()) +
                       R"(,"uri":"data:application/octet-stream;base64,)" + base64(bytes) + R"("}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},
   {"buffer":0,"byteOffset":36,"byteLength":)" + std::to_string(4 * n) + R"(},
   {"buffer":0,"byteOffset":)" + std::to_string(36 + 4 * n) + R"(,"byteLength":)" + std::to_string(12 * n) + R"(}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
   {"bufferView":1,"componentType":5126,"count":)" + std::to_string(n) + R"(,"type":"SCALAR"},
   {"bufferView":2,"componentType":5126,"count":)" + std::to_string(n) + R"(,"type":"VEC3"}]})";
    std::string path = out_dir() + "/" + name + ".gltf";
    std::ofstream(path) << json;
    return path;
}

std::string error_of(const std::string& path, const import::Options& options = {}) {
    try {
        import::load(path, options);
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

// ---- Real files ----

TEST(ImportSimpleSkin, SkeletonClipAndAHandComputedVertex) {
    const std::string path = models + "/glTF2/simple_skin/simple_skin.gltf";
    const animation::Model model = import::load(path);
    EXPECT_EQ(model.skeleton.size(), 3u);  // the mesh node (scene root) and two joints
    ASSERT_EQ(model.clips.size(), 1u);
    EXPECT_NEAR(model.clips[0].duration(), 5.5f, 1e-5f);
    EXPECT_EQ(model.clips[0].key_count(animation::Channel::rotation), 12u);
    ASSERT_EQ(model.meshes.size(), 1u);
    EXPECT_EQ(model.meshes[0].vertex_count(), 10u);
    EXPECT_EQ(model.meshes[0].triangle_count(), 8u);
    EXPECT_EQ(model.meshes[0].max_influences(), 2);

    // Joint 1 (node 2) sits at (0,1,0) and turns about Z: 45 degrees at 0.5 s, 90 at 1.0 s
    // (keys). Its inverse bind matrix in the file is translate(-0.5, -1, 0), not the inverse of
    // its rest position, so the top right vertex (1,2,0), which belongs to it alone, lands at
    // (0,1,0) + R(angle) (0.5, 1, 0).
    std::size_t top = 99;
    for (std::size_t v = 0; v < model.meshes[0].positions.size(); ++v)
        if (model.meshes[0].positions[v] == glm::vec3(1, 2, 0)) top = v;
    ASSERT_NE(top, 99u);
    auto expected = [](float degrees) {
        float a = glm::radians(degrees);
        return glm::vec2(0.5f * std::cos(a) - std::sin(a), 1.0f + 0.5f * std::sin(a) + std::cos(a));
    };
    // The file's keys are rounded: (0, 0, 0.383, 0.924) at 0.5 s is 45.03 degrees.
    const float key_half = glm::degrees(2.0f * std::atan2(0.383f, 0.924f));
    const float angles[] = {0.0f, key_half, 0.5f * (key_half + 90.0f), 90.0f};
    const float times[] = {0.0f, 0.5f, 0.75f, 1.0f};
    for (int i = 0; i < 4; ++i) {
        // Between the keys at 0.5 and 1.0 s the slerp is halfway at 0.75 s (same axis).
        const float t = times[i];
        glm::vec2 want = expected(angles[i]);
        glm::vec3 got = animation::pose_model(model, 0, t)[0].positions[top];
        EXPECT_NEAR(got.x, want.x, 1e-5f) << t;
        EXPECT_NEAR(got.y, want.y, 1e-5f) << t;
        EXPECT_NEAR(got.z, 0.0f, 1e-5f) << t;
    }
    // 1.0 s by hand: (0.5, 1) turned 90 degrees is (-1, 0.5); plus (0, 1).
    glm::vec3 at_one = animation::pose_model(model, 0, 1.0f)[0].positions[top];
    EXPECT_NEAR(at_one.x, -1.0f, 1e-5f);
    EXPECT_NEAR(at_one.y, 1.5f, 1e-5f);
}

TEST(ImportSimpleSkin, MatchesTheReference) { check_against_reference(models + "/glTF2/simple_skin/simple_skin.gltf"); }

TEST(ImportHuesitos, JointsClipsAndReference) {
    const std::string path = models + "/FBX/huesitos.fbx";
    const animation::Model model = import::load(path);
    EXPECT_EQ(model.skeleton.size(), 12u);
    EXPECT_EQ(model.skeleton.find("Bone.008"), 10);
    ASSERT_EQ(model.clips.size(), 1u);
    EXPECT_EQ(model.clips[0].name(), "Armature|Action");
    EXPECT_NEAR(model.clips[0].duration(), 1.56f, 1e-3f);
    ASSERT_EQ(model.meshes.size(), 1u);
    EXPECT_EQ(model.meshes[0].joints.size(), 9u);
    EXPECT_EQ(model.meshes[0].max_influences(), 4);
    check_against_reference(path);
}

// animation_with_skeleton.fbx has 1515 of its 2464 vertices weighted to 5 or 6 bones: kept
// whole when asked, its CPU pose matches the reference skinning all of them, while the 4
// largest (the GPU's arrays, renormalised) land measurably elsewhere.
TEST(ImportInfluences, EightKeepsEveryWeightOfAFileWithSix) {
    const std::string path = models + "/FBX/animation_with_skeleton.fbx";
    import::Options options;
    options.max_influences = 8;
    const animation::Model wide = import::load(path, options);
    const animation::Model four = import::load(path);
    ASSERT_EQ(wide.meshes.size(), four.meshes.size());
    int widest = 0;
    for (std::size_t m = 0; m < wide.meshes.size(); ++m) {
        const animation::SkinnedMesh& mesh = wide.meshes[m];
        widest = std::max(widest, mesh.max_influences());
        EXPECT_EQ(four.meshes[m].wide_influences, 0);
        EXPECT_LE(four.meshes[m].max_influences(), 4);
        if (!mesh.wide_influences) continue;
        const std::size_t k = std::size_t(mesh.wide_influences);
        ASSERT_EQ(mesh.wide_weights.size(), k * mesh.vertex_count());
        for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
            float sum = 0.0f;
            for (std::size_t i = 0; i < k; ++i) {
                sum += mesh.wide_weights[v * k + i];
                if (i) {
                    EXPECT_LE(mesh.wide_weights[v * k + i], mesh.wide_weights[v * k + i - 1]) << "largest first";
                }
            }
            EXPECT_NEAR(sum, 1.0f, 1e-5f);
            // The GPU's four: the same skeleton joints and weights as a 4-influence import
            // (the palettes may number them differently: Assimp drops bones left without weights).
            std::map<int, float> gpu, reference;
            for (int i = 0; i < 4; ++i) {
                if (mesh.weights[v][i] > 0.0f) gpu[mesh.joints[mesh.joint_slots[v][i]]] += mesh.weights[v][i];
                const animation::SkinnedMesh& other = four.meshes[m];
                if (other.weights[v][i] > 0.0f) reference[other.joints[other.joint_slots[v][i]]] += other.weights[v][i];
            }
            ASSERT_EQ(gpu.size(), reference.size()) << "vertex " << v;
            for (const auto& [joint, weight] : reference) EXPECT_NEAR(gpu[joint], weight, 1e-5f) << "vertex " << v;
        }
    }
    EXPECT_EQ(widest, 6);
    check_against_reference(path, 64, 8);

    // Through the child process too (the model's binary form carries the wide arrays).
    const animation::Model isolated = import::load_isolated(path, options);
    ASSERT_EQ(isolated.meshes.size(), wide.meshes.size());
    for (std::size_t m = 0; m < wide.meshes.size(); ++m) {
        EXPECT_EQ(isolated.meshes[m].wide_influences, wide.meshes[m].wide_influences);
        EXPECT_EQ(isolated.meshes[m].wide_joint_slots, wide.meshes[m].wide_joint_slots);
        EXPECT_EQ(isolated.meshes[m].wide_weights, wide.meshes[m].wide_weights);
    }

    // The 4 largest alone are not the file's skin: somewhere they miss by more than the
    // reference tolerance (so the comparison above is not passing on the first four alone).
    Reference reference(path, 64, 8);
    ASSERT_NE(reference.scene, nullptr);
    const double tolerance = 1e-4 * diagonal(reference.pose(-1, 0.0));
    double worst = 0.0;
    for (int clip = 0; clip < int(four.clips.size()); ++clip)
        for (double f : {0.25, 0.5, 0.77}) {
            const double t = f * std::max(double(four.clips[std::size_t(clip)].duration()), 1.0);
            const auto mine = animation::pose_model(four, clip, float(t));
            const auto theirs = reference.pose(clip, t);
            for (std::size_t m = 0; m < mine.size(); ++m)
                for (std::size_t v = 0; v < theirs[m].size(); ++v) {
                    const glm::vec3& a = mine[m].positions[v];
                    worst = std::max(worst, double((aiVector3D(a.x, a.y, a.z) - theirs[m][v]).Length()));
                }
        }
    EXPECT_GT(worst, 10.0 * tolerance);
}

TEST(ImportInfluences, OutsideOneToEightIsRefused) {
    for (int n : {0, 9, -1}) {
        import::Options options;
        options.max_influences = n;
        try {
            import::load(models + "/glTF2/simple_skin/simple_skin.gltf", options);
            ADD_FAILURE() << n << " was accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("options.max_influences is " + std::to_string(n) + ", it must be 1 to 8"),
                      std::string::npos)
                << e.what();
        }
    }
}

TEST(ImportSplit, SplitForASmallPaletteStillMatches) {
    // Testwuson.X skins one mesh with 37 bones; with 16 slots it has to be split.
    const std::string path = models + "/X/Testwuson.X";
    import::Options options;
    options.max_palette_joints = 16;
    const animation::Model whole = import::load(path);
    const animation::Model model = import::load(path, options);
    EXPECT_GT(model.meshes.size(), whole.meshes.size());
    for (const auto& mesh : model.meshes) EXPECT_LE(mesh.joints.size(), 16u);
    check_against_reference(path, 16);
}

TEST(ImportAnimTestX, BoneWithoutNodeKeepsItsBindPose) {
    const std::string path = models + "/X/anim_test.x";
    const animation::Model model = import::load(path);
    EXPECT_EQ(model.skeleton.size(), 4u);
    ASSERT_EQ(model.clips.size(), 1u);
    EXPECT_EQ(model.clips[0].name(), "cylinder_test");
    EXPECT_NEAR(model.clips[0].duration(), 1.0f, 1e-5f);
    bool warned = false;
    for (auto& w : model.warnings) warned = warned || w.find("bone 'joint3' has no node") != std::string::npos;
    EXPECT_TRUE(warned);
    check_against_reference(path);
}

TEST(ImportAnimTestX, RefusesTheMissingBoneWhenAsked) {
    import::Options options;
    options.missing_bone_node = import::MissingBoneNode::refuse;
    const std::string path = models + "/X/anim_test.x";
    EXPECT_EQ(error_of(path, options), "import: " + path + ": bone 'joint3' has no node in the hierarchy");
}

TEST(ImportFiles, MoreFilesMatchTheReference) {
    // Every file is part of assimp-testmodels, a required package: a missing one is a failure,
    // and the count of files compared says the loop did not pass by skipping.
    int compared = 0;
    for (const char* file : {"X/BCN_Epileptic.X", "X/Testwuson.X", "FBX/animation_with_skeleton.fbx",
                             "CSM/ThomasFechten.csm", "ASE/MotionCaptureROM.ase", "BVH/01_01.bvh",
                             "Collada/anims_with_full_rotations_between_keys.DAE"}) {
        const std::string path = models + "/" + file;
        SCOPED_TRACE(path);
        ASSERT_TRUE(std::filesystem::exists(path));
        animation::Model model;
        try {
            model = import::load(path);
        } catch (const Error& e) {
            ADD_FAILURE() << e.what();
            continue;
        }
        EXPECT_FALSE(model.meshes.empty());  // Assimp gives even the BVH skeleton a mesh
        check_against_reference(path);
        ++compared;
    }
    EXPECT_EQ(compared, 7);
}

// The per-frame skinned box (animation::skinned_bounds, what shadow culling and footprints use)
// holds every vertex pose_model puts out, for real files' clips (animation_with_skeleton.fbx
// also with its 6 influences kept); and which meshes are closed.
TEST(ImportFiles, SkinnedBoundsHoldEveryPosedVertex) {
    int meshes = 0, closed = 0;
    for (const char* file : {"glTF2/simple_skin/simple_skin.gltf", "FBX/huesitos.fbx", "X/anim_test.x", "X/BCN_Epileptic.X",
                             "X/Testwuson.X", "FBX/animation_with_skeleton.fbx", "CSM/ThomasFechten.csm",
                             "Collada/anims_with_full_rotations_between_keys.DAE", "8:FBX/animation_with_skeleton.fbx"}) {
        const bool wide = std::string_view(file).starts_with("8:");
        const std::string path = models + "/" + (file + (wide ? 2 : 0));
        if (!std::filesystem::exists(path)) continue;
        SCOPED_TRACE(path + (wide ? " with 8 influences" : ""));
        import::Options options;
        options.max_influences = wide ? 8 : 4;
        const animation::Model model = import::load(path, options);
        std::vector<std::vector<animation::Aabb>> slots;
        for (const auto& mesh : model.meshes) {
            slots.push_back(animation::slot_bounds(mesh));
            ++meshes;
            closed += animation::encloses_volume(mesh.positions, mesh.indices);
        }
        std::vector<glm::mat4> joint_models(model.skeleton.size());
        const int clips = std::max(1, int(model.clips.size()));
        for (int clip = 0; clip < clips; ++clip) {
            const bool rest = model.clips.empty();
            const float duration = rest ? 0.0f : model.clips[std::size_t(clip)].duration();
            for (int k = 0; k < 8; ++k) {
                const float t = duration * float(k) / 8.0f;
                animation::Pose locals(model.skeleton);
                if (!rest) {
                    const animation::Clip& c = model.clips[std::size_t(clip)];
                    animation::SamplingContext context(c);
                    ASSERT_TRUE((animation::SamplingJob{&c, t, animation::Wrap::loop, &context, model.skeleton.rest(), locals}.run()));
                }
                ASSERT_TRUE((animation::LocalToModelJob{&model.skeleton, locals, joint_models}.run()));
                const auto posed = animation::pose_model(model, rest ? -1 : clip, t);
                for (std::size_t m = 0; m < model.meshes.size(); ++m) {
                    const auto& mesh = model.meshes[m];
                    std::vector<animation::AffineRows> rows(mesh.joints.size());
                    ASSERT_TRUE((animation::PaletteJob{joint_models, mesh.joints, mesh.inverse_bind, {}, rows, {}}.run()));
                    const animation::Aabb box = animation::skinned_bounds(slots[m], rows);
                    const float slack = 1e-4f * (1.0f + glm::length(box.max - box.min));
                    for (const glm::vec3& p : posed[m].positions)
                        ASSERT_TRUE(glm::all(glm::greaterThanEqual(p, box.min - slack)) &&
                                    glm::all(glm::lessThanEqual(p, box.max + slack)))
                            << "mesh " << m << " clip " << clip << " t " << t;
                }
            }
        }
    }
    EXPECT_GT(meshes, 8);
    std::printf("%d of %d meshes enclose a volume (their depth pass culls back faces)\n", closed, meshes);
}

// ---- Bad input ----

TEST(ImportBadInput, UnreadableFileNamesPathAndAssimpMessage) {
    const std::string missing = out_dir() + "/no_such_model.fbx";
    std::string e = error_of(missing);
    EXPECT_EQ(e.rfind("import: " + missing + ": ", 0), 0u) << e;
    EXPECT_NE(e.find("Unable to open file"), std::string::npos) << e;

    const std::string garbage = out_dir() + "/garbage.obj2";
    std::ofstream(garbage) << "this is not a model\x01\x02\x03";
    e = error_of(garbage);
    EXPECT_EQ(e.rfind("import: " + garbage + ": ", 0), 0u) << e;
    EXPECT_GT(e.size(), ("import: " + garbage + ": ").size() + 5) << e;
}

TEST(ImportBadInput, NonFiniteKeysAreRefusedNamingClipAndJoint) {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::string path = write_animated_triangle("nan_keys", {0.0f, 1.0f}, {0, 0, 0, nan, 0, 0});
    EXPECT_EQ(error_of(path), "import: " + path + ": clip 'slide' joint 'mover': translation key 1 is not finite");
    path = write_animated_triangle("inf_value", {0.0f, 1.0f}, {0, 0, 0, 0, inf, 0});
    EXPECT_EQ(error_of(path), "import: " + path + ": clip 'slide' joint 'mover': translation key 1 is not finite");
    // An infinite key time: glTF samplers are read from the file itself, so the key is named.
    path = write_animated_triangle("inf_time", {0.0f, inf}, {0, 0, 0, 1, 0, 0});
    EXPECT_EQ(error_of(path), "import: " + path + ": clip 'slide' joint 'mover': translation key 1 is not finite");
    // The same file with finite keys loads.
    path = write_animated_triangle("good_keys", {0.0f, 1.0f}, {0, 0, 0, 1, 0, 0});
    EXPECT_NO_THROW(import::load(path));
}

TEST(ImportBadInput, UnsortedKeysAreSortedWithAWarningOrRefused) {
    // The last key stays last (Assimp's validation refuses keys after the duration).
    const std::string path =
        write_animated_triangle("unsorted_keys", {0.0f, 2.0f, 1.0f, 3.0f}, {0, 0, 0, 2, 0, 0, 1, 0, 0, 3, 0, 0});
    const animation::Model model = import::load(path);
    ASSERT_EQ(model.clips.size(), 1u);
    bool warned = false;
    for (auto& w : model.warnings) warned = warned || w.find("not sorted; sorted them") != std::string::npos;
    EXPECT_TRUE(warned);
    // Sorted: keys (0 s, 0), (1 s, 1), (2 s, 2): x = 1.5 at 1.5 s.
    auto posed = animation::pose_model(model, 0, 1.5f, animation::SkinningMethod::linear, animation::Wrap::clamp);
    EXPECT_NEAR(posed[0].positions[0].x, 1.5f, 1e-5f);

    import::Options options;
    options.refuse_unsorted_keys = true;
    EXPECT_EQ(error_of(path, options),
              "import: " + path + ": clip 'slide' joint 'mover': translation key times are not sorted");
}

TEST(ImportBadInput, TooManyJointsForThePaletteGiveTheNumbers) {
    const std::string path = models + "/FBX/huesitos.fbx";
    import::Options options;
    options.max_palette_joints = 2;
    std::string e = error_of(path, options);
    EXPECT_NE(e.find("palette joints, more than the limit of 2"), std::string::npos) << e;
    EXPECT_EQ(e.rfind("import: " + path + ": mesh 'Cylinder' needs ", 0), 0u) << e;
    options.max_palette_joints = 1;
    e = error_of(path, options);
    EXPECT_NE(e.find("at least 2"), std::string::npos) << e;
}
