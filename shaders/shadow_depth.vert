// Depth pass for shadow maps: position only (skinned with SINEW_SKINNED, through the same
// chunk as the lit pass, so shadows follow the mesh).
layout(location = 0) in vec3 aPosition;

#ifdef SINEW_SKINNED
#include "skinning.glsl"
#endif

uniform mat4 uLightViewProj;
uniform mat4 uModel;

void main() {
#ifdef SINEW_SKINNED
    vec3 position = skin_position(skin_matrix(), aPosition);
#else
    vec3 position = aPosition;
#endif
    gl_Position = uLightViewProj * (uModel * vec4(position, 1.0));
}
