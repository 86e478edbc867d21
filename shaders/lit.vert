// Position, normal and UV into view space, with the handbook's names: uNormalMat is the
// inverse transpose of the model-view matrix, so normals stay perpendicular under scaling.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUV;

uniform mat4 uModelView;
uniform mat4 uProjection;
uniform mat4 uNormalMat;

out vec3 vPosViewSpace;
out vec3 vNormalViewSpace;
out vec2 vUV;
#ifdef SINEW_SHADOWS
#include "shadow_vertex.glsl"
// World space, for the shadow lookup: uModel places the mesh.
uniform mat4 uModel;
#endif

void main() {
    vec4 position = uModelView * vec4(aPosition, 1.0);
    vPosViewSpace = position.xyz;
    vNormalViewSpace = normalize(vec3(uNormalMat * vec4(aNormal, 0.0)));
    vUV = aUV;
#ifdef SINEW_SHADOWS
    shadow_vertex(vec3(uModel * vec4(aPosition, 1.0)), transpose(inverse(mat3(uModel))) * aNormal, -position.z);
#endif
    gl_Position = uProjection * position;
}
