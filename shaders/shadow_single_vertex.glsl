// The vertex half of one directional (orthographic) or spot (perspective) light's shadow lookup
// (shadow_single.glsl is the fragment half): call shadow_single_vertex(world_position,
// world_normal) once per vertex. The shadow coordinate is linear in the (normal-offset) world
// position, homogeneous for a spot light, so interpolating it and dividing per pixel is exact
// over a flat triangle. set_single_shadow_uniforms (sinew/shadows/shadow_uniforms.hpp) sets:
//   uShadowMatrixSingle         world -> shadow texture space (projective for a spot light)
//   uShadowSingleNormalOffset   x: world units (directional), y: world units per unit of
//                               distance from the light (spot), both times sin(angle to light)
//   uShadowSinglePerspective    1 for a spot light
//   uShadowSingleLightPosition  spot: world position
//   uShadowSingleLightDirection directional: world, from the light into the scene
uniform mat4 uShadowMatrixSingle;
uniform vec2 uShadowSingleNormalOffset;
uniform int uShadowSinglePerspective;
uniform vec3 uShadowSingleLightPosition;
uniform vec3 uShadowSingleLightDirection;

out vec4 vShadowSingleCoord;

void shadow_single_vertex(vec3 world_position, vec3 world_normal) {
    vec3 n = normalize(world_normal);
    vec3 to_point = world_position - uShadowSingleLightPosition;
    float distance_to_light = length(to_point);
    vec3 light_direction = uShadowSinglePerspective != 0 ? to_point / max(distance_to_light, 1e-6)
                                                         : uShadowSingleLightDirection;
    float cos_light = clamp(dot(n, -light_direction), -1.0, 1.0);
    float sin_light = sqrt(1.0 - cos_light * cos_light);
    float offset = uShadowSingleNormalOffset.x + uShadowSingleNormalOffset.y * distance_to_light;
    vShadowSingleCoord = uShadowMatrixSingle * vec4(world_position + n * (offset * sin_light), 1.0);
}
