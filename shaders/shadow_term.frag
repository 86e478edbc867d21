// uShadowTermMode 0: r = visibility, g = (cascade + 1) / 8, b = lambert term, unshaded, for
// tests. 1: a grey Lambert-lit surface times visibility. 2: the same tinted by the cascade.
// With SINEW_SHADOW_SINGLE the single map (shadow_single.glsl) replaces the cascades; g is then
// 1/8 everywhere.
#ifdef SINEW_SHADOW_SINGLE
#include "shadow_single.glsl"
uniform int uShadowSinglePerspective;
uniform vec3 uShadowSingleLightPosition;
uniform vec3 uShadowSingleLightDirection;
#else
#include "shadow.glsl"
uniform vec3 uShadowLightDirection;
#endif

in vec3 vWorldPosition;
in vec3 vWorldNormal;

uniform int uShadowTermMode;
uniform vec3 uBaseColor;

out vec4 fragColor;

void main() {
#ifdef SINEW_SHADOW_SINGLE
    float visibility = shadow_visibility_single();
    int cascade = 0;
    vec3 to_light = uShadowSinglePerspective != 0 ? normalize(uShadowSingleLightPosition - vWorldPosition)
                                                  : -uShadowSingleLightDirection;
#else
    float visibility = shadow_visibility();
    int cascade = shadow_cascade_read();
    vec3 to_light = -uShadowLightDirection;
#endif
    float lambert = max(dot(normalize(vWorldNormal), to_light), 0.0);
    if (uShadowTermMode == 0) {
        fragColor = vec4(visibility, float(cascade + 1) / 8.0, lambert, 1.0);
        return;
    }
    vec3 color = uBaseColor * (0.25 + 0.75 * lambert * visibility);
#ifndef SINEW_SHADOW_SINGLE
    if (uShadowTermMode == 2) color *= mix(vec3(1.0), shadow_cascade_color(cascade), 0.6);
#endif
    fragColor = vec4(color, 1.0);
}
