// The vertex half of the cascaded shadow lookup (shadow.glsl is the fragment half): call
// shadow_vertex(world_position, world_normal) once per vertex. Every cascade's light view is the
// same rotation followed by a translation, and its projection is orthographic, so a cascade's
// shadow-texture coordinates are an exact per-axis scale and offset of the light-space position
// (set_shadow_uniforms derives them). The light-space position and the normal-offset direction
// are linear over a flat triangle, so computing them here and interpolating them is exact there;
// the fragment stage only picks a cascade, scales and samples.
//
//   uShadowLightSpace      world -> light space: the rotation every cascade's light view shares
//   uShadowLightDirection  world, from the light into the scene (normalised)
uniform mat4 uShadowLightSpace;
uniform vec3 uShadowLightDirection;

out vec3 vShadowPosition;      // light space
out vec3 vShadowNormalOffset;  // light space: the unit normal times sin(angle to the light)

void shadow_vertex(vec3 world_position, vec3 world_normal) {
    vec3 n = normalize(world_normal);
    // The receiver moves along its normal by an amount growing with the angle to the light:
    // nothing where the light hits head-on, where the slope-scaled depth bias suffices.
    float cos_light = clamp(dot(n, -uShadowLightDirection), -1.0, 1.0);
    float sin_light = sqrt(1.0 - cos_light * cos_light);
    vShadowPosition = (uShadowLightSpace * vec4(world_position, 1.0)).xyz;
    vShadowNormalOffset = mat3(uShadowLightSpace) * (n * sin_light);
}
