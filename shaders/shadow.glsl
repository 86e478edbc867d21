// Cascaded shadow sampling for the lit pass. The C++ side (sinew/shadows/shadow_uniforms.hpp,
// set_shadow_uniforms) sets every uniform below from a CascadeSet and binds the array.
//
//   uShadowMap              sampler2DArrayShadow, a layer per cascade, compare LEQUAL
//   uShadowMatrices[i]      world -> shadow texture space ([0,1]^3) of cascade i
//   uShadowSplits[i]        view depths: cascade i covers [splits[i], splits[i+1])
//   uShadowCascadeCount     1..SINEW_MAX_CASCADES
//   uShadowBlendBand        fraction of a cascade's range, at its far end, blended into the next
//   uShadowNormalOffsets[i] world units a receiver moves along its normal in cascade i
//   uShadowTexelSize        1 / resolution (texture space)
//   uShadowPcfRadius        0: one hardware 2x2 tap; r: (2r+1)^2 taps
//   uShadowLightDirection   world, from the light into the scene (normalised)
//   uShadowCascadeColors[i] the cascade tints (red, green, blue, yellow, ...)
//
// Positions outside a cascade's map, or beyond the last split, read as lit: GLES 3.0 has no
// border colour, and clamp-to-edge would smear the edge texels' shadow outward.
#ifndef SINEW_MAX_CASCADES
#define SINEW_MAX_CASCADES 8
#endif

uniform highp sampler2DArrayShadow uShadowMap;
uniform mat4 uShadowMatrices[SINEW_MAX_CASCADES];
uniform float uShadowSplits[SINEW_MAX_CASCADES + 1];
uniform int uShadowCascadeCount;
uniform float uShadowBlendBand;
uniform float uShadowNormalOffsets[SINEW_MAX_CASCADES];
uniform float uShadowTexelSize;
uniform int uShadowPcfRadius;
uniform vec3 uShadowLightDirection;
uniform vec3 uShadowCascadeColors[SINEW_MAX_CASCADES];

// The cascade for a view depth (positive distance along the camera's forward), -1 beyond.
int shadow_cascade(float view_depth) {
    for (int i = 0; i < SINEW_MAX_CASCADES; ++i) {
        if (i >= uShadowCascadeCount) break;
        if (view_depth < uShadowSplits[i + 1]) return i;
    }
    return -1;
}

vec3 shadow_cascade_color(int cascade) {
    return cascade < 0 ? vec3(1.0) : uShadowCascadeColors[cascade];
}

float shadow_sample_cascade(int cascade, vec3 world_position, vec3 world_normal) {
    vec3 n = normalize(world_normal);
    float cos_light = clamp(dot(n, -uShadowLightDirection), -1.0, 1.0);
    float sin_light = sqrt(1.0 - cos_light * cos_light);
    vec3 p = world_position + n * (uShadowNormalOffsets[cascade] * sin_light);
    vec4 s = uShadowMatrices[cascade] * vec4(p, 1.0);
    vec3 t = s.xyz / s.w;
    if (t.x < 0.0 || t.x > 1.0 || t.y < 0.0 || t.y > 1.0 || t.z > 1.0) return 1.0;
    float layer = float(cascade);
    if (uShadowPcfRadius <= 0) return texture(uShadowMap, vec4(t.xy, layer, t.z));
    float sum = 0.0;
    float taps = 0.0;
    for (int y = -uShadowPcfRadius; y <= uShadowPcfRadius; ++y) {
        for (int x = -uShadowPcfRadius; x <= uShadowPcfRadius; ++x) {
            vec2 uv = t.xy + vec2(float(x), float(y)) * uShadowTexelSize;
            sum += texture(uShadowMap, vec4(uv, layer, t.z));
            taps += 1.0;
        }
    }
    return sum / taps;
}

// 1 lit, 0 in shadow. view_depth as for shadow_cascade; world_normal need not be normalised.
float shadow_visibility(vec3 world_position, vec3 world_normal, float view_depth) {
    int cascade = shadow_cascade(view_depth);
    if (cascade < 0) return 1.0;
    float visibility = shadow_sample_cascade(cascade, world_position, world_normal);
    int next = cascade + 1;
    if (next < uShadowCascadeCount && uShadowBlendBand > 0.0) {
        float start = uShadowSplits[next] - uShadowBlendBand * (uShadowSplits[next] - uShadowSplits[cascade]);
        if (view_depth > start) {
            float t = (view_depth - start) / (uShadowSplits[next] - start);
            visibility = mix(visibility, shadow_sample_cascade(next, world_position, world_normal), t);
        }
    }
    return visibility;
}
