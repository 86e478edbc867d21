// One directional (orthographic) or spot (perspective) light's shadow map for a lit pass.
// set_single_shadow_uniforms (sinew/shadows/shadow_uniforms.hpp) sets:
//   uShadowMapSingle            sampler2DShadow, compare LEQUAL
//   uShadowMatrixSingle         world -> shadow texture space (projective for a spot light)
//   uShadowSingleNormalOffset   x: world units (directional), y: world units per unit of
//                               distance from the light (spot), both times sin(angle to light)
//   uShadowSingleTexelSize      1 / resolution
//   uShadowSinglePcfRadius      0: one hardware 2x2 tap; r: (2r+1)^2 taps
//   uShadowSinglePerspective    1 for a spot light
//   uShadowSingleLightPosition  spot: world position
//   uShadowSingleLightDirection directional: world, from the light into the scene
// Outside the map (or behind a spot light) reads as lit.
uniform highp sampler2DShadow uShadowMapSingle;
uniform mat4 uShadowMatrixSingle;
uniform vec2 uShadowSingleNormalOffset;
uniform float uShadowSingleTexelSize;
uniform int uShadowSinglePcfRadius;
uniform int uShadowSinglePerspective;
uniform vec3 uShadowSingleLightPosition;
uniform vec3 uShadowSingleLightDirection;

float shadow_visibility_single(vec3 world_position, vec3 world_normal) {
    vec3 n = normalize(world_normal);
    vec3 to_point = world_position - uShadowSingleLightPosition;
    float distance_to_light = length(to_point);
    vec3 light_direction = uShadowSinglePerspective != 0 ? to_point / max(distance_to_light, 1e-6)
                                                         : uShadowSingleLightDirection;
    float cos_light = clamp(dot(n, -light_direction), -1.0, 1.0);
    float sin_light = sqrt(1.0 - cos_light * cos_light);
    float offset = uShadowSingleNormalOffset.x + uShadowSingleNormalOffset.y * distance_to_light;
    vec4 s = uShadowMatrixSingle * vec4(world_position + n * (offset * sin_light), 1.0);
    if (s.w <= 0.0) return 1.0;
    vec3 t = s.xyz / s.w;
    if (t.x < 0.0 || t.x > 1.0 || t.y < 0.0 || t.y > 1.0 || t.z > 1.0) return 1.0;
    if (uShadowSinglePcfRadius <= 0) return texture(uShadowMapSingle, t);
    float sum = 0.0;
    float taps = 0.0;
    for (int y = -uShadowSinglePcfRadius; y <= uShadowSinglePcfRadius; ++y) {
        for (int x = -uShadowSinglePcfRadius; x <= uShadowSinglePcfRadius; ++x) {
            sum += texture(uShadowMapSingle, vec3(t.xy + vec2(float(x), float(y)) * uShadowSingleTexelSize, t.z));
            taps += 1.0;
        }
    }
    return sum / taps;
}
