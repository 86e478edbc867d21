// The vertex half of the cascaded shadow lookup (shadow.glsl is the fragment half): call
// shadow_vertex(world_position, world_normal, view_depth) once per vertex, view_depth the
// positive distance along the camera's forward (-z in view space). It writes, for every cascade
// compiled in (SINEW_SHADOW_CASCADES, from shadows::shadow_defines), the receiver's coordinates
// in that cascade's shadow texture, normal offset included, so the fragment stage only picks
// one and samples. Every cascade's light view is the same rotation followed by a translation
// and its projection is orthographic, so cascade i's texture coordinates are an exact per-axis
// scale and offset of the light-space position (set_shadow_uniforms derives them): linear over
// a flat triangle, so interpolating them is exact there. It also writes where the vertex lies in
// each blend band and in the shadowed range, affine in the view depth and so exact to
// interpolate too: the fragment stage compares them with its dither threshold instead of
// reading the band uniforms per pixel (on llvmpipe a frame with 4 cascades costs 4-6% less).
//
//   uShadowLightSpace       world -> light space: the rotation every cascade's light view shares
//   uShadowLightDirection   world, from the light into the scene (normalised)
//   uShadowScales[i]        light space -> cascade i's shadow texture space ([0,1]^3):
//   uShadowOffsets[i]         t = light_space_position * scale + offset
//   uShadowNormalOffsets[i] world units a receiver moves along its normal in cascade i
//   uShadowDepthRange, uShadowBlendStarts[i], uShadowBlendWidths[i]: as in shadow.glsl
#ifndef SINEW_SHADOW_CASCADES
#define SINEW_SHADOW_CASCADES 8
#endif
uniform mat4 uShadowLightSpace;
uniform vec3 uShadowLightDirection;
uniform vec3 uShadowScales[SINEW_SHADOW_CASCADES];
uniform vec3 uShadowOffsets[SINEW_SHADOW_CASCADES];
uniform float uShadowNormalOffsets[SINEW_SHADOW_CASCADES];
uniform vec2 uShadowDepthRange;
uniform float uShadowBlendStarts[SINEW_SHADOW_CASCADES];
uniform float uShadowBlendWidths[SINEW_SHADOW_CASCADES];

out vec3 vShadowCoords[SINEW_SHADOW_CASCADES];  // cascade i's shadow texture space
// i >= 1: how far into the band toward cascade i, (view_depth - start) / width: >= the pixel's
// threshold (in [0, 1)) reads cascade i. A band of no width is a step within 1e-6 of its start;
// a band out of reach (a start past 1e30) is -1.
out float vShadowBands[SINEW_SHADOW_CASCADES];
out vec2 vShadowRange;  // view_depth - splits[0], splits[count] - view_depth: covered when x >= 0, y > 0

void shadow_vertex(vec3 world_position, vec3 world_normal, float view_depth) {
    vec3 n = normalize(world_normal);
    // The receiver moves along its normal by an amount growing with the angle to the light:
    // nothing where the light hits head-on, where the slope-scaled depth bias suffices.
    float cos_light = clamp(dot(n, -uShadowLightDirection), -1.0, 1.0);
    float sin_light = sqrt(1.0 - cos_light * cos_light);
    vec3 position = (uShadowLightSpace * vec4(world_position, 1.0)).xyz;
    vec3 offset = mat3(uShadowLightSpace) * (n * sin_light);
    for (int i = 0; i < SINEW_SHADOW_CASCADES; ++i)
        vShadowCoords[i] = (position + offset * uShadowNormalOffsets[i]) * uShadowScales[i] + uShadowOffsets[i];
    vShadowBands[0] = 0.0;
    for (int i = 1; i < SINEW_SHADOW_CASCADES; ++i)
        vShadowBands[i] = uShadowBlendStarts[i] < 1e30 ? (view_depth - uShadowBlendStarts[i]) / max(uShadowBlendWidths[i], 1e-6) : -1.0;
    vShadowRange = vec2(view_depth - uShadowDepthRange.x, uShadowDepthRange.y - view_depth);
}
