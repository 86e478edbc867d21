// One directional or spot light's shadow map, the fragment half: the vertex stage calls
// shadow_single_vertex() (shadow_single_vertex.glsl). set_single_shadow_uniforms also sets:
//   uShadowMapSingle            sampler2DShadow, compare LEQUAL
//   uShadowSingleTexelSize      1 / resolution
// The kernel is shadow.glsl's: SINEW_SHADOW_PCF_RADIUS, compiled in.
// Outside the map (or behind a spot light) reads as lit.
uniform highp sampler2DShadow uShadowMapSingle;
uniform float uShadowSingleTexelSize;
#ifndef SINEW_SHADOW_PCF_RADIUS
#define SINEW_SHADOW_PCF_RADIUS 0
#endif

in vec4 vShadowSingleCoord;

float shadow_visibility_single() {
    vec4 s = vShadowSingleCoord;
    vec3 t = s.xyz / (s.w > 0.0 ? s.w : 1.0);
#if SINEW_SHADOW_PCF_RADIUS == 0
    float visibility = texture(uShadowMapSingle, t);
#elif SINEW_SHADOW_PCF_RADIUS == 1
    // As shadow.glsl: a 3x3-texel tent from four bilinear compares half a texel off centre.
    float h = 0.5 * uShadowSingleTexelSize;
    float visibility = 0.25 * (texture(uShadowMapSingle, vec3(t.xy + vec2(-h, -h), t.z)) +
                               texture(uShadowMapSingle, vec3(t.xy + vec2(h, -h), t.z)) +
                               texture(uShadowMapSingle, vec3(t.xy + vec2(-h, h), t.z)) +
                               texture(uShadowMapSingle, vec3(t.xy + vec2(h, h), t.z)));
#else
    float sum = 0.0;
    for (int y = -SINEW_SHADOW_PCF_RADIUS; y <= SINEW_SHADOW_PCF_RADIUS; ++y) {
        for (int x = -SINEW_SHADOW_PCF_RADIUS; x <= SINEW_SHADOW_PCF_RADIUS; ++x) {
            sum += texture(uShadowMapSingle, vec3(t.xy + vec2(float(x), float(y)) * uShadowSingleTexelSize, t.z));
        }
    }
    float visibility = sum / float((2 * SINEW_SHADOW_PCF_RADIUS + 1) * (2 * SINEW_SHADOW_PCF_RADIUS + 1));
#endif
    bool inside = s.w > 0.0 && all(greaterThanEqual(t.xy, vec2(0.0))) && all(lessThanEqual(t, vec3(1.0)));
    return inside ? visibility : 1.0;
}
