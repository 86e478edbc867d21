// The lit pass for skinned meshes: skinned into model space by the palette, placed in the
// world by uModel, then into view space with the handbook's varyings (lit.frag shades it).
// With SINEW_CAPTURE the model-space skinned position and normal are also written out for
// transform feedback, so tests can compare the GPU's skinning with the CPU reference.
#include "skinning.glsl"
#ifdef SINEW_SHADOWS
#include "shadow_vertex.glsl"
#endif

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUV;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;

out vec3 vPosViewSpace;
out vec3 vNormalViewSpace;
out vec2 vUV;
#ifdef SINEW_CAPTURE
out vec3 vSkinnedPosition;
out vec3 vSkinnedNormal;
#endif

void main() {
    SkinMatrix m = skin_matrix();
    vec3 position = skin_position(m, aPosition);
    vec3 normal = skin_normal(m, aNormal);
#ifdef SINEW_CAPTURE
    vSkinnedPosition = position;
    vSkinnedNormal = normal;
#endif
    vec4 world = uModel * vec4(position, 1.0);
    // uModel places a character: rotation, translation and uniform scale, so its 3x3 turns
    // normals correctly up to length.
    vec3 world_normal = mat3(uModel) * normal;
    vec4 view = uView * world;
#ifdef SINEW_SHADOWS
    shadow_vertex(world.xyz, world_normal, -view.z);
#endif
    vPosViewSpace = view.xyz;
    vNormalViewSpace = normalize(mat3(uView) * world_normal);
    vUV = aUV;
    gl_Position = uProjection * view;
}
