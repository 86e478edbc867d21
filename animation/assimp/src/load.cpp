#include "gltf_samplers.hpp"

#include <sinew/animation/error.hpp>
#include <sinew/import/load.hpp>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <optional>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace sinew::import {

using namespace sinew::animation;

namespace {

glm::mat4 to_glm(const aiMatrix4x4& m) {
    // Assimp is row-major with column vectors; glm is column-major.
    return glm::mat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4,
                     m.c4, m.d4);
}

bool finite(const aiMatrix4x4& m) {
    const float* p = &m.a1;
    for (int i = 0; i < 16; ++i)
        if (!std::isfinite(p[i])) return false;
    return true;
}

std::string name_of(const aiString& s, const std::string& fallback) {
    return s.length ? std::string(s.C_Str(), s.length) : fallback;
}

struct Context {
    const std::string& path;
    const Options& options;
    const aiScene& scene;
    Model& model;
    std::unordered_map<std::string, const aiNode*> first_node;  // name -> first node (preorder)
    std::unordered_map<const aiNode*, std::int32_t> joint_of;

    [[noreturn]] void fail(const std::string& what) const { throw Error("import: " + path + ": " + what); }
    void warn(const std::string& what) const { model.warnings.push_back("import: " + path + ": " + what); }
};

// Preorder over the whole tree, iteratively (files can be deep), parents before children.
template <class F>
void preorder(const aiNode* root, F&& visit) {
    std::vector<std::pair<const aiNode*, const aiNode*>> stack{{root, nullptr}};
    while (!stack.empty()) {
        auto [node, parent] = stack.back();
        stack.pop_back();
        visit(node, parent);
        for (unsigned i = node->mNumChildren; i-- > 0;)
            if (node->mChildren[i]) stack.push_back({node->mChildren[i], node});
    }
}

void build_skeleton(Context& c) {
    const aiScene& scene = c.scene;
    std::unordered_map<const aiNode*, const aiNode*> parent_of;
    std::vector<const aiNode*> order;
    preorder(scene.mRootNode, [&](const aiNode* node, const aiNode* parent) {
        parent_of[node] = parent;
        order.push_back(node);
        c.first_node.emplace(std::string(node->mName.C_Str(), node->mName.length), node);
    });

    std::unordered_set<const aiNode*> needed{scene.mRootNode};
    auto need = [&](const aiNode* n) {
        while (n && needed.insert(n).second) n = parent_of[n];
    };
    for (const aiNode* node : order)
        if (node->mNumMeshes) need(node);
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        const aiMesh* mesh = scene.mMeshes[m];
        for (unsigned b = 0; b < mesh->mNumBones; ++b) {
            auto it = c.first_node.find(std::string(mesh->mBones[b]->mName.C_Str(), mesh->mBones[b]->mName.length));
            if (it != c.first_node.end()) need(it->second);
        }
    }

    std::vector<std::string> names;
    std::vector<std::int32_t> parents;
    std::vector<Transform> rest;
    for (const aiNode* node : order) {
        if (!needed.count(node)) continue;
        if (names.size() >= Skeleton::max_joints)
            c.fail("more than " + std::to_string(Skeleton::max_joints) + " joints");
        std::string name(node->mName.C_Str(), node->mName.length);
        if (!finite(node->mTransformation)) c.fail("node '" + name + "' has a non-finite transform");
        c.joint_of[node] = std::int32_t(names.size());
        const aiNode* parent = parent_of[node];
        parents.push_back(parent ? c.joint_of.at(parent) : Skeleton::no_parent);
        glm::mat4 local = to_glm(node->mTransformation);
        Transform t = decompose(local);
        glm::mat4 back = to_matrix(t);
        float err = 0.0f, size = 1e-6f;
        for (int i = 0; i < 4; ++i)
            for (int k = 0; k < 3; ++k) {
                err = std::max(err, std::abs(back[i][k] - local[i][k]));
                size = std::max(size, std::abs(local[i][k]));
            }
        if (err > 1e-4f * size)
            c.warn("node '" + name + "' has a sheared transform; its rest pose keeps only T, R, S");
        names.push_back(std::move(name));
        rest.push_back(t);
    }
    c.model.skeleton = Skeleton(std::move(names), std::move(parents), std::move(rest));
}

std::int32_t joint_for(const Context& c, const aiString& name) {
    auto it = c.first_node.find(std::string(name.C_Str(), name.length));
    if (it == c.first_node.end()) return -1;
    auto j = c.joint_of.find(it->second);
    return j == c.joint_of.end() ? -1 : j->second;
}

template <class Key, class Value, class Convert>
void read_keys(const Context& c, const std::string& clip, const std::string& joint, const char* what,
               const Key* keys, unsigned count, double ticks_per_second, Convert convert,
               std::vector<float>& times, std::vector<Value>& values) {
    times.clear();
    values.clear();
    std::vector<std::pair<float, Value>> sorted;
    sorted.reserve(count);
    bool unsorted = false;
    for (unsigned k = 0; k < count; ++k) {
        double t = keys[k].mTime / ticks_per_second;
        Value v = convert(keys[k].mValue);
        bool ok = std::isfinite(t) && std::abs(t) < 1e30;
        for (int i = 0; i < Value::length(); ++i) ok = ok && std::isfinite(v[i]);
        if (!ok)
            c.fail("clip '" + clip + "' joint '" + joint + "': " + what + " key " + std::to_string(k) +
                   " is not finite");
        if (k && float(t) < sorted.back().first) unsorted = true;
        sorted.push_back({float(t), v});
    }
    if (unsorted) {
        if (c.options.refuse_unsorted_keys)
            c.fail("clip '" + clip + "' joint '" + joint + "': " + what + " key times are not sorted");
        std::stable_sort(sorted.begin(), sorted.end(), [](auto& a, auto& b) { return a.first < b.first; });
        c.warn("clip '" + clip + "' joint '" + joint + "': " + what + " key times were not sorted; sorted them");
    }
    for (auto& [t, v] : sorted) {
        times.push_back(t);
        values.push_back(v);
    }
}

void build_clips(Context& c) {
    const Skeleton& skeleton = c.model.skeleton;
    std::vector<float> times;
    std::vector<glm::vec3> vectors;
    std::vector<glm::quat> quats;
    for (unsigned a = 0; a < c.scene.mNumAnimations; ++a) {
        const aiAnimation* anim = c.scene.mAnimations[a];
        std::string name = name_of(anim->mName, "clip " + std::to_string(a));
        double tps = anim->mTicksPerSecond != 0.0 ? anim->mTicksPerSecond : 25.0;
        double duration = anim->mDuration / tps;
        if (!std::isfinite(duration) || duration < 0.0 || !std::isfinite(tps) || tps < 0.0 || duration > 1e30)
            c.fail("clip '" + name + "': duration " + std::to_string(anim->mDuration) + " ticks at " +
                   std::to_string(anim->mTicksPerSecond) + " ticks/s is not usable");
        Clip clip(name, float(duration), skeleton.size());
        std::vector<bool> animated(skeleton.size(), false);
        for (unsigned ch = 0; ch < anim->mNumChannels; ++ch) {
            const aiNodeAnim* channel = anim->mChannels[ch];
            std::int32_t joint = joint_for(c, channel->mNodeName);
            if (joint < 0) continue;  // animates a node that moves no bone and no mesh
            std::string joint_name = skeleton.name(std::size_t(joint));
            if (animated[std::size_t(joint)]) {
                c.warn("clip '" + name + "' joint '" + joint_name + "': a second channel, ignored");
                continue;
            }
            animated[std::size_t(joint)] = true;
            auto vec = [](const aiVector3D& v) { return glm::vec3(v.x, v.y, v.z); };
            auto quat = [](const aiQuaternion& q) { return glm::quat(q.w, q.x, q.y, q.z); };
            read_keys(c, name, joint_name, "translation", channel->mPositionKeys, channel->mNumPositionKeys, tps,
                      vec, times, vectors);
            if (!times.empty()) clip.set_translation(std::size_t(joint), times, vectors);
            read_keys(c, name, joint_name, "rotation", channel->mRotationKeys, channel->mNumRotationKeys, tps,
                      quat, times, quats);
            for (std::size_t k = 0; k < quats.size(); ++k)
                if (glm::dot(quats[k], quats[k]) < 1e-20f)
                    c.fail("clip '" + name + "' joint '" + joint_name + "': rotation key " + std::to_string(k) +
                           " has zero length");
            if (!times.empty()) clip.set_rotation(std::size_t(joint), times, quats);
            read_keys(c, name, joint_name, "scale", channel->mScalingKeys, channel->mNumScalingKeys, tps, vec,
                      times, vectors);
            if (!times.empty()) clip.set_scale(std::size_t(joint), times, vectors);
        }
        c.model.clips.push_back(std::move(clip));
    }
}

// glTF node index -> Assimp node, walking both trees side by side: Assimp 5.2.5 keeps glTF's
// nodes and their children in order, and hangs several scene roots under a node it adds.
// Empty when the two trees differ, so no key is given to the wrong joint.
std::vector<const aiNode*> map_gltf_nodes(const detail::GltfFile& file, const aiNode* root) {
    std::vector<const aiNode*> map(file.children.size(), nullptr);
    std::vector<std::pair<std::size_t, const aiNode*>> stack;
    if (file.scene_roots.size() == 1) {
        stack.push_back({file.scene_roots[0], root});
    } else {
        if (root->mNumChildren != file.scene_roots.size()) return {};
        for (std::size_t i = 0; i < file.scene_roots.size(); ++i) stack.push_back({file.scene_roots[i], root->mChildren[i]});
    }
    while (!stack.empty()) {
        auto [index, node] = stack.back();
        stack.pop_back();
        if (!node || map[index]) return {};  // a node reached twice: not a tree
        map[index] = node;
        const auto& children = file.children[index];
        if (children.size() != node->mNumChildren) return {};
        for (std::size_t i = 0; i < children.size(); ++i) stack.push_back({children[i], node->mChildren[i]});
    }
    return map;
}

// One track as the file writes it: checked like Assimp's keys (finite, sorted or sorted with a
// warning, rotations of non-zero length), then given to the clip with its interpolation.
template <class Value>
void set_exact_track(const Context& c, Clip& clip, std::size_t joint, const char* what, std::vector<float> times,
                     std::vector<Value> values, Interpolation interpolation) {
    const std::string where = "clip '" + clip.name() + "' joint '" + c.model.skeleton.name(joint) + "': ";
    const std::size_t per_key = interpolation == Interpolation::cubic ? 3 : 1;
    for (std::size_t k = 0; k < times.size(); ++k) {
        bool ok = std::isfinite(times[k]) && std::abs(times[k]) < 1e30f;
        for (std::size_t i = 0; i < per_key; ++i)
            for (int e = 0; e < Value::length(); ++e) ok = ok && std::isfinite(values[k * per_key + i][e]);
        if (!ok) c.fail(where + what + " key " + std::to_string(k) + " is not finite");
        if constexpr (std::is_same_v<Value, glm::quat>) {
            const glm::quat& q = values[k * per_key + (per_key == 3 ? 1 : 0)];
            if (glm::dot(q, q) < 1e-20f) c.fail(where + "rotation key " + std::to_string(k) + " has zero length");
        }
    }
    if (!std::is_sorted(times.begin(), times.end())) {
        if (c.options.refuse_unsorted_keys) c.fail(where + what + " key times are not sorted");
        std::vector<std::size_t> order(times.size());
        std::iota(order.begin(), order.end(), std::size_t(0));
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });
        std::vector<float> sorted_times;
        std::vector<Value> sorted_values;
        for (std::size_t k : order) {
            sorted_times.push_back(times[k]);
            for (std::size_t i = 0; i < per_key; ++i) sorted_values.push_back(values[k * per_key + i]);
        }
        times = std::move(sorted_times);
        values = std::move(sorted_values);
        c.warn(where + what + " key times were not sorted; sorted them");
    }
    if (times.empty()) return;
    if constexpr (std::is_same_v<Value, glm::quat>) clip.set_rotation(joint, times, values, interpolation);
    else if (std::string_view(what) == "translation") clip.set_translation(joint, times, values, interpolation);
    else clip.set_scale(joint, times, values, interpolation);
}

// The clips of a glTF 2.0 file from its own samplers (STEP and CUBICSPLINE kept), one per
// animation in the file's order, as Assimp makes them. False when the file's node tree or
// animations do not line up with Assimp's scene; the caller then keeps Assimp's keys.
bool build_gltf_clips(Context& c, const detail::GltfFile& file) {
    if (file.animations.size() != c.scene.mNumAnimations) return false;
    const std::vector<const aiNode*> nodes = map_gltf_nodes(file, c.scene.mRootNode);
    if (nodes.empty()) return false;
    const Skeleton& skeleton = c.model.skeleton;
    for (std::size_t a = 0; a < file.animations.size(); ++a) {
        const detail::GltfAnimation& anim = file.animations[a];
        std::string name = name_of(c.scene.mAnimations[a]->mName, anim.name.empty() ? "clip " + std::to_string(a) : anim.name);
        float duration = 0.0f;
        for (const detail::GltfTrack& track : anim.tracks)
            for (float t : track.times)
                if (std::isfinite(t)) duration = std::max(duration, t);
        Clip clip(name, duration, skeleton.size());
        std::vector<std::array<bool, 3>> animated(skeleton.size(), {false, false, false});
        for (const detail::GltfTrack& track : anim.tracks) {
            const aiNode* node = nodes[track.node];
            auto found = node ? c.joint_of.find(node) : c.joint_of.end();
            if (found == c.joint_of.end()) continue;  // moves a node that moves no bone and no mesh
            const std::size_t joint = std::size_t(found->second);
            const char* what = track.channel == Channel::translation ? "translation"
                               : track.channel == Channel::rotation  ? "rotation"
                                                                     : "scale";
            if (animated[joint][std::size_t(track.channel)]) {
                c.warn("clip '" + name + "' joint '" + skeleton.name(joint) + "': a second " + what + " channel, ignored");
                continue;
            }
            animated[joint][std::size_t(track.channel)] = true;
            if (track.channel == Channel::rotation)
                set_exact_track(c, clip, joint, what, track.times, track.rotations, track.interpolation);
            else
                set_exact_track(c, clip, joint, what, track.times, track.vectors, track.interpolation);
        }
        c.model.clips.push_back(std::move(clip));
    }
    return true;
}

void build_meshes(Context& c) {
    const aiScene& scene = c.scene;
    std::vector<glm::mat4> skeleton_inverse_bind(c.model.skeleton.size(), glm::mat4(1.0f));
    std::vector<bool> has_inverse_bind(c.model.skeleton.size(), false);
    std::unordered_set<std::string> warned_bones;
    std::vector<bool> referenced(scene.mNumMeshes, false);

    preorder(scene.mRootNode, [&](const aiNode* node, const aiNode*) {
        for (unsigned i = 0; i < node->mNumMeshes; ++i) {
            unsigned index = node->mMeshes[i];
            if (index >= scene.mNumMeshes || !scene.mMeshes[index]) continue;
            referenced[index] = true;
            const aiMesh* mesh = scene.mMeshes[index];
            if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !mesh->mNumVertices) continue;
            SkinnedMesh out;
            out.name = name_of(mesh->mName, "mesh " + std::to_string(index));
            out.node = c.joint_of.at(node);
            out.material = mesh->mMaterialIndex < scene.mNumMaterials ? std::int32_t(mesh->mMaterialIndex) : -1;

            const unsigned n = mesh->mNumVertices;
            out.positions.resize(n);
            out.normals.assign(n, glm::vec3(0.0f, 0.0f, 1.0f));
            out.uvs.assign(n, glm::vec2(0.0f));
            for (unsigned v = 0; v < n; ++v) {
                const aiVector3D& p = mesh->mVertices[v];
                out.positions[v] = {p.x, p.y, p.z};
                if (mesh->mNormals) out.normals[v] = {mesh->mNormals[v].x, mesh->mNormals[v].y, mesh->mNormals[v].z};
                if (mesh->mTextureCoords[0])
                    out.uvs[v] = {mesh->mTextureCoords[0][v].x, mesh->mTextureCoords[0][v].y};
            }
            for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
                const aiFace& face = mesh->mFaces[f];
                if (face.mNumIndices != 3) continue;
                if (face.mIndices[0] >= n || face.mIndices[1] >= n || face.mIndices[2] >= n) continue;
                out.indices.insert(out.indices.end(), face.mIndices, face.mIndices + 3);
            }

            // Palette slots: one per bone, plus one for the mesh's own node when some vertex
            // (or a bone without a node) needs it.
            std::int32_t node_slot = -1;
            auto get_node_slot = [&] {
                if (node_slot < 0) {
                    node_slot = std::int32_t(out.joints.size());
                    out.joints.push_back(std::uint16_t(out.node));
                    out.inverse_bind.push_back(glm::mat4(1.0f));
                }
                return node_slot;
            };
            struct Influence {
                std::int32_t slot;
                float weight;
            };
            const int kept = c.options.max_influences;
            std::vector<std::array<Influence, 8>> influences(n);
            for (auto& list : influences) list.fill({0, 0.0f});
            std::vector<std::uint8_t> counts(n, 0);
            bool bad_weight = false;
            for (unsigned b = 0; b < mesh->mNumBones; ++b) {
                const aiBone* bone = mesh->mBones[b];
                std::string bone_name = name_of(bone->mName, "");
                std::int32_t joint = joint_for(c, bone->mName);
                std::int32_t slot;
                if (joint < 0) {
                    if (c.options.missing_bone_node == MissingBoneNode::refuse)
                        c.fail("bone '" + bone_name + "' has no node in the hierarchy");
                    if (warned_bones.insert(bone_name).second)
                        c.warn("bone '" + bone_name + "' has no node in the hierarchy; its vertices keep their "
                               "bind pose (they follow the mesh's node)");
                    slot = get_node_slot();
                } else {
                    if (!finite(bone->mOffsetMatrix)) c.fail("bone '" + bone_name + "' has a non-finite offset matrix");
                    slot = std::int32_t(out.joints.size());
                    out.joints.push_back(std::uint16_t(joint));
                    glm::mat4 offset = to_glm(bone->mOffsetMatrix);
                    out.inverse_bind.push_back(offset);
                    if (!has_inverse_bind[std::size_t(joint)]) {
                        has_inverse_bind[std::size_t(joint)] = true;
                        skeleton_inverse_bind[std::size_t(joint)] = offset;
                    }
                }
                for (unsigned k = 0; k < bone->mNumWeights; ++k) {
                    const aiVertexWeight& vw = bone->mWeights[k];
                    if (vw.mVertexId >= n) {
                        bad_weight = true;
                        continue;
                    }
                    if (!std::isfinite(vw.mWeight) || vw.mWeight < 0.0f) {
                        bad_weight = true;
                        continue;
                    }
                    if (vw.mWeight == 0.0f) continue;
                    auto& list = influences[vw.mVertexId];
                    std::uint8_t& count = counts[vw.mVertexId];
                    // Same slot twice (a bone without node shares the node slot): add up.
                    bool merged = false;
                    for (int i = 0; i < count; ++i)
                        if (list[i].slot == slot) {
                            list[i].weight += vw.mWeight;
                            merged = true;
                        }
                    if (merged) continue;
                    if (count < kept) {
                        list[count++] = {slot, vw.mWeight};
                    } else {
                        // LimitBoneWeights already keeps `kept`; stay safe if it did not.
                        auto smallest = std::min_element(list.begin(), list.begin() + kept,
                                                         [](auto& a, auto& b2) { return a.weight < b2.weight; });
                        if (smallest->weight < vw.mWeight) *smallest = {slot, vw.mWeight};
                    }
                }
            }
            if (bad_weight) c.warn("mesh '" + out.name + "': weights out of range or not finite, ignored");
            out.joint_slots.resize(n);
            out.weights.resize(n);
            const int widest = n ? int(*std::max_element(counts.begin(), counts.end())) : 0;
            if (widest > 4) {
                out.wide_influences = widest;
                out.wide_joint_slots.assign(std::size_t(widest) * n, 0);
                out.wide_weights.assign(std::size_t(widest) * n, 0.0f);
            }
            for (unsigned v = 0; v < n; ++v) {
                auto& list = influences[v];
                int count = counts[v];
                float total = 0.0f;
                for (int i = 0; i < count; ++i) total += list[i].weight;
                if (count == 0 || !(total > 0.0f)) {
                    list[0] = {get_node_slot(), 1.0f};
                    count = 1;
                    total = 1.0f;
                }
                std::sort(list.begin(), list.begin() + count, [](auto& a, auto& b2) { return a.weight > b2.weight; });
                for (int i = 0; i < count && out.wide_influences; ++i) {
                    out.wide_joint_slots[std::size_t(v) * std::size_t(widest) + std::size_t(i)] = std::uint16_t(list[i].slot);
                    out.wide_weights[std::size_t(v) * std::size_t(widest) + std::size_t(i)] = list[i].weight / total;
                }
                // The GPU's four: the largest, renormalised.
                if (count > 4) {
                    count = 4;
                    total = list[0].weight + list[1].weight + list[2].weight + list[3].weight;
                }
                glm::u16vec4 slots(0);
                glm::vec4 weights(0.0f);
                for (int i = 0; i < count; ++i) {
                    slots[i] = std::uint16_t(list[i].slot);
                    weights[i] = list[i].weight / total;
                }
                out.joint_slots[v] = slots;
                out.weights[v] = weights;
            }
            if (out.joints.size() > c.options.max_palette_joints)
                c.fail("mesh '" + out.name + "' needs " + std::to_string(out.joints.size()) +
                       " palette joints, more than the limit of " + std::to_string(c.options.max_palette_joints) +
                       " (SplitByBoneCount could not split it further)");
            c.model.meshes.push_back(std::move(out));
        }
    });
    for (unsigned m = 0; m < scene.mNumMeshes; ++m)
        if (!referenced[m])
            c.warn("mesh '" + name_of(scene.mMeshes[m]->mName, "mesh " + std::to_string(m)) +
                   "' is referenced by no node; skipped");

    Skeleton& s = c.model.skeleton;
    std::vector<std::string> names(s.names().begin(), s.names().end());
    std::vector<std::int32_t> parents(s.parents().begin(), s.parents().end());
    std::vector<Transform> rest(s.rest().begin(), s.rest().end());
    s = Skeleton(std::move(names), std::move(parents), std::move(rest), std::move(skeleton_inverse_bind));
}

void build_materials(Context& c) {
    const aiScene& scene = c.scene;
    std::error_code ec;
    std::filesystem::path folder = std::filesystem::absolute(std::filesystem::path(c.path), ec).parent_path();
    for (unsigned t = 0; t < scene.mNumTextures; ++t) {
        const aiTexture* tex = scene.mTextures[t];
        EmbeddedTexture out;
        out.name = tex->mFilename.length ? std::string(tex->mFilename.C_Str()) : "*" + std::to_string(t);
        if (tex->mHeight == 0) {
            out.format = std::string(tex->achFormatHint, strnlen(tex->achFormatHint, HINTMAXTEXTURELEN));
            const auto* bytes = reinterpret_cast<const std::uint8_t*>(tex->pcData);
            if (bytes) out.bytes.assign(bytes, bytes + tex->mWidth);
        } else {
            out.format = "rgba8";
            out.width = int(tex->mWidth);
            out.height = int(tex->mHeight);
            std::size_t count = std::size_t(tex->mWidth) * tex->mHeight;
            out.bytes.resize(count * 4);
            for (std::size_t i = 0; i < count && tex->pcData; ++i) {
                const aiTexel& p = tex->pcData[i];
                out.bytes[i * 4 + 0] = p.r;
                out.bytes[i * 4 + 1] = p.g;
                out.bytes[i * 4 + 2] = p.b;
                out.bytes[i * 4 + 3] = p.a;
            }
        }
        c.model.textures.push_back(std::move(out));
    }
    for (unsigned m = 0; m < scene.mNumMaterials; ++m) {
        const aiMaterial* mat = scene.mMaterials[m];
        Material out;
        aiString name;
        if (mat->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.name = name.C_Str();
        aiColor4D color;
        if (mat->Get(AI_MATKEY_BASE_COLOR, color) == AI_SUCCESS) {
            out.base_color = {color.r, color.g, color.b, color.a};
        } else if (mat->Get(AI_MATKEY_COLOR_DIFFUSE, color) == AI_SUCCESS) {
            out.base_color = {color.r, color.g, color.b, color.a};
            float opacity = 1.0f;
            if (mat->Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS) out.base_color.a = opacity;
        }
        aiString texture;
        bool has = mat->GetTexture(aiTextureType_BASE_COLOR, 0, &texture) == AI_SUCCESS ||
                   mat->GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS;
        if (has && texture.length) {
            out.base_color_texture_written = texture.C_Str();
            if (const aiTexture* embedded = scene.GetEmbeddedTexture(texture.C_Str())) {
                for (unsigned t = 0; t < scene.mNumTextures; ++t)
                    if (scene.mTextures[t] == embedded) out.embedded_texture = std::int32_t(t);
                out.base_color_texture_found = out.embedded_texture >= 0;
            } else {
                std::string written = out.base_color_texture_written;
                std::replace(written.begin(), written.end(), '\\', '/');
                std::filesystem::path p(written);
                std::filesystem::path candidates[] = {p.is_absolute() ? p : folder / p, folder / p.filename()};
                for (auto& candidate : candidates) {
                    std::filesystem::path normal = candidate.lexically_normal();
                    if (std::filesystem::is_regular_file(normal, ec)) {
                        out.base_color_texture = normal.string();
                        out.base_color_texture_found = true;
                        break;
                    }
                }
            }
        }
        c.model.materials.push_back(std::move(out));
    }
}

// Assimp 5.2.5 hangs on some files before any step runs: a file whose extension no importer
// claims is tried against every format by content (a raw glTF .bin buffer spins for
// minutes), and the OFF reader believes any vertex count in its header. Refuse those first.
void check_before_reading(const std::string& path, const Assimp::Importer& importer) {
    std::filesystem::path p(path);
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    std::error_code ec;
    if (!std::filesystem::exists(p, ec)) return;  // Assimp says so in its own words
    if (std::filesystem::is_directory(p, ec)) throw Error("import: " + path + ": is a folder, not a model file");
    if (ext.empty() || !importer.IsExtensionSupported(ext))
        throw Error("import: " + path + ": '" + (ext.empty() ? std::string("(no extension)") : ext) +
                    "' is not a file type Assimp reads");
    if (ext == ".off" || ext == ".noff" || ext == ".coff") {
        std::FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) return;
        char header[256] = {};
        std::size_t got = std::fread(header, 1, sizeof header - 1, f);
        std::fclose(f);
        header[got] = 0;
        const char* c = header;
        while (*c && !std::isdigit(static_cast<unsigned char>(*c))) {
            if (*c == '#') while (*c && *c != '\n') ++c;
            else ++c;
        }
        unsigned long long vertices = std::strtoull(c, nullptr, 10);
        auto size = std::filesystem::file_size(p, ec);
        // Every vertex needs at least "0 0 0\n".
        if (!ec && vertices > size / 6 + 1)
            throw Error("import: " + path + ": the OFF header promises " + std::to_string(vertices) +
                        " vertices, more than a file of " + std::to_string(size) + " bytes can hold");
    }
}

}  // namespace

Model load(const std::string& path, const Options& options) {
    if (options.max_palette_joints < 2)
        throw Error("import: " + path + ": options.max_palette_joints is " +
                    std::to_string(options.max_palette_joints) + ", at least 2 are needed");
    if (options.max_influences < 1 || options.max_influences > 8)
        throw Error("import: " + path + ": options.max_influences is " + std::to_string(options.max_influences) +
                    ", it must be 1 to 8");
    Assimp::Importer importer;
    importer.SetPropertyInteger(AI_CONFIG_PP_LBW_MAX_WEIGHTS, options.max_influences);
    // One slot stays free for the mesh's own node (unweighted vertices). Assimp 5.2.5's
    // SplitByBoneCount never finishes (allocating without end) when one triangle has more
    // bones than the limit, and a triangle can have 3 x 4 (3 x max_influences above 4); below
    // that the check after conversion refuses with the numbers instead.
    const std::size_t split_limit = std::clamp<std::size_t>(options.max_palette_joints - 1,
                                                            3 * std::size_t(std::max(4, options.max_influences)), 1 << 20);
    importer.SetPropertyInteger(AI_CONFIG_PP_SBBC_MAX_BONES, int(split_limit));
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const unsigned flags = aiProcess_Triangulate | aiProcess_LimitBoneWeights | aiProcess_GenSmoothNormals |
                           aiProcess_SplitByBoneCount | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                           aiProcess_ValidateDataStructure;
    check_before_reading(path, importer);
    const aiScene* scene = importer.ReadFile(path, flags);
    if (!scene) {
        std::string message = importer.GetErrorString();
        throw Error("import: " + path + ": " + (message.empty() ? "Assimp could not read it" : message));
    }
    if (!scene->mRootNode) throw Error("import: " + path + ": the file has no node hierarchy");

    Model model;
    model.source = path;
    Context c{path, options, *scene, model, {}, {}};
    build_skeleton(c);
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    std::optional<detail::GltfFile> gltf;
    if (ext == ".gltf" || ext == ".glb") gltf = detail::read_gltf_animations(path);
    if (!gltf || !build_gltf_clips(c, *gltf)) {
        if (gltf)
            c.warn("the glTF node tree or animation list differs from Assimp's scene; its keys are played as "
                   "Assimp reads them (STEP as linear, CUBICSPLINE without tangents)");
        model.clips.clear();
        build_clips(c);
    }
    build_meshes(c);
    build_materials(c);
    return model;
}

}  // namespace sinew::import
