#include <sinew/animation/error.hpp>
#include <sinew/animation/hierarchy.hpp>
#include <sinew/animation/model_pose.hpp>
#include <sinew/animation/palette.hpp>
#include <sinew/animation/pose.hpp>

namespace sinew::animation {

std::vector<PosedMesh> pose_model(const Model& model, int clip, float seconds, SkinningMethod method, Wrap wrap) {
    const Skeleton& skeleton = model.skeleton;
    if (clip >= int(model.clips.size()))
        throw Error("pose: clip " + std::to_string(clip) + " does not exist (the model has " +
                    std::to_string(model.clips.size()) + ")");
    Pose locals(skeleton);
    if (clip >= 0) {
        const Clip& c = model.clips[std::size_t(clip)];
        if (c.joint_count() != skeleton.size())
            throw Error("pose: clip '" + c.name() + "' has " + std::to_string(c.joint_count()) +
                        " joints, the skeleton " + std::to_string(skeleton.size()));
        SamplingContext context(c);
        SamplingJob sampling{&c, seconds, wrap, &context, skeleton.rest(), locals};
        if (!sampling.run()) throw Error("pose: sampling clip '" + c.name() + "' failed");
    }
    std::vector<glm::mat4> models(skeleton.size());
    LocalToModelJob hierarchy{&skeleton, locals, models};
    if (!hierarchy.run()) throw Error("pose: local-to-model failed");
    return pose_model(model, models, method);
}

std::vector<PosedMesh> pose_model(const Model& model, std::span<const glm::mat4> models, SkinningMethod method) {
    if (models.size() != model.skeleton.size())
        throw Error("pose: " + std::to_string(models.size()) + " model matrices for " +
                    std::to_string(model.skeleton.size()) + " joints");
    std::vector<PosedMesh> out(model.meshes.size());
    std::vector<glm::mat4> palette;
    std::vector<DualQuat> dqs;
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        const SkinnedMesh& mesh = model.meshes[m];
        palette.resize(mesh.joints.size());
        PaletteJob palette_job{models, mesh.joints, mesh.inverse_bind, palette, {}, {}};
        if (!palette_job.run()) throw Error("pose: mesh '" + mesh.name + "': palette failed");
        dqs.resize(palette.size());
        to_dual_quaternions(palette, dqs);
        out[m].positions.resize(mesh.vertex_count());
        out[m].normals.resize(mesh.vertex_count());
        SkinningJob skinning{method, palette, dqs, mesh.joint_slots, mesh.weights, mesh.positions,
                             mesh.normals, out[m].positions, out[m].normals};
        if (mesh.wide_influences > 0 && mesh.vertex_count() > 0) {
            // Every influence the import kept (the 4-influence arrays are the GPU's). The
            // streams carry no sizes, so the arrays are checked here.
            const std::size_t n = mesh.vertex_count(), k = std::size_t(mesh.wide_influences);
            if (mesh.wide_influences > 8 || (!mesh.normals.empty() && mesh.normals.size() < n) ||
                mesh.wide_joint_slots.size() < n * k || mesh.wide_weights.size() < n * k)
                throw Error("pose: mesh '" + mesh.name + "': " + std::to_string(mesh.wide_influences) +
                            " influences a vertex, but its normals, slots or weights are fewer than its " +
                            std::to_string(n) + " vertices need");
            SkinningStreams& s = skinning.streams;
            s.vertex_count = mesh.vertex_count();
            s.influences = mesh.wide_influences;
            s.joint_slots = mesh.wide_joint_slots.data();
            s.weights = mesh.wide_weights.data();
            s.positions = &mesh.positions[0].x;
            s.out_positions = &out[m].positions[0].x;
            if (!mesh.normals.empty()) {
                s.normals = &mesh.normals[0].x;
                s.out_normals = &out[m].normals[0].x;
            }
        }
        if (!skinning.validate() || !skinning.run()) throw Error("pose: mesh '" + mesh.name + "': skinning failed");
    }
    return out;
}

}  // namespace sinew::animation
