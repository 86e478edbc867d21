// Receivers for the shadow term view and the shadow tests: world position and normal, and the
// cascaded lookup's varyings (shadow_vertex.glsl) for the view the cascades were fitted to.
#ifdef SINEW_SHADOW_SINGLE
#include "shadow_single_vertex.glsl"
#else
#include "shadow_vertex.glsl"
#endif
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProjection;
// The view the cascades were fitted to (usually uView; the tests move it alone).
uniform mat4 uCascadeView;

out vec3 vWorldPosition;
out vec3 vWorldNormal;

void main() {
    vec4 world = uModel * vec4(aPosition, 1.0);
    vWorldPosition = world.xyz;
    vWorldNormal = mat3(uModel) * aNormal;
#ifdef SINEW_SHADOW_SINGLE
    shadow_single_vertex(vWorldPosition, vWorldNormal);
#else
    shadow_vertex(vWorldPosition, vWorldNormal, -(uCascadeView * world).z);
#endif
    gl_Position = uProjection * (uView * world);
}
