// The vertex half of the cascaded shadow lookup (shadow.glsl is the fragment half): call
// shadow_vertex(world_position, world_normal) once per vertex. It writes, for every cascade
// compiled in (SINEW_SHADOW_CASCADES, from shadows::shadow_defines), the receiver's coordinates
// in that cascade's shadow texture, normal offset included, so the fragment stage only picks
// one and samples. Every cascade's light view is the same rotation followed by a translation
// and its projection is orthographic, so cascade i's texture coordinates are an exact per-axis
// scale and offset of the light-space position (set_shadow_uniforms derives them): linear over
// a flat triangle, so interpolating them is exact there.
//
//   uShadowLightSpace       world -> light space: the rotation every cascade's light view shares
//   uShadowLightDirection   world, from the light into the scene (normalised)
//   uShadowScales[i]        light space -> cascade i's shadow texture space ([0,1]^3):
//   uShadowOffsets[i]         t = light_space_position * scale + offset
//   uShadowNormalOffsets[i] world units a receiver moves along its normal in cascade i
#ifndef SINEW_SHADOW_CASCADES
#define SINEW_SHADOW_CASCADES 8
#endif
uniform mat4 uShadowLightSpace;
uniform vec3 uShadowLightDirection;
uniform vec3 uShadowScales[SINEW_SHADOW_CASCADES];
uniform vec3 uShadowOffsets[SINEW_SHADOW_CASCADES];
uniform float uShadowNormalOffsets[SINEW_SHADOW_CASCADES];

out vec3 vShadowCoords[SINEW_SHADOW_CASCADES];  // cascade i's shadow texture space

void shadow_vertex(vec3 world_position, vec3 world_normal) {
    vec3 n = normalize(world_normal);
    // The receiver moves along its normal by an amount growing with the angle to the light:
    // nothing where the light hits head-on, where the slope-scaled depth bias suffices.
    float cos_light = clamp(dot(n, -uShadowLightDirection), -1.0, 1.0);
    float sin_light = sqrt(1.0 - cos_light * cos_light);
    vec3 position = (uShadowLightSpace * vec4(world_position, 1.0)).xyz;
    vec3 offset = mat3(uShadowLightSpace) * (n * sin_light);
    for (int i = 0; i < SINEW_SHADOW_CASCADES; ++i)
        vShadowCoords[i] = (position + offset * uShadowNormalOffsets[i]) * uShadowScales[i] + uShadowOffsets[i];
}
