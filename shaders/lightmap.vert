// Static geometry lit by its lightmap (sinew::lightmap): positions and normals are already in
// world space, aUV is the base texture's set and aLightmapUV (location 6) the atlas's own,
// the second UV set of the one-pass version.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUV;
layout(location = 6) in vec2 aLightmapUV;

uniform mat4 uView;
uniform mat4 uProjection;

out vec2 vUV;
out vec2 vLightmapUV;
out vec3 vWorldNormal;

#ifdef SINEW_SHADOWS
#include "shadow_vertex.glsl"
#endif

void main() {
    vec4 view = uView * vec4(aPosition, 1.0);
    vUV = aUV;
    vLightmapUV = aLightmapUV;
    vWorldNormal = aNormal;
#ifdef SINEW_SHADOWS
    shadow_vertex(aPosition, aNormal, -view.z);
#endif
    gl_Position = uProjection * view;
}
