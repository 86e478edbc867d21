// uLightmapPass
//   0  the base colour alone: the unlit frame, and the first of the handbook's two passes
//   1  the lightmap alone: the second pass, multiplied onto the first by blending
//      (glBlendFunc(GL_DST_COLOR, GL_ZERO): the handbook says "alpha blending", but it is the
//      destination colour, not alpha, that the map multiplies)
//   2  base times lightmap in one pass, through the second UV set
//   3  r = the sun's visibility as baked, g = 1 on the ground (uGround), for the agreement check
//   4  r = the sun's visibility by the real-time cascades (SINEW_SHADOWS), g as in 3
// With SINEW_SHADOWS, passes 1 and 2 also take the real-time cascades' shadows of dynamic
// casters (the character): the sun's part of the baked light, uSunIrradiance * N.L where the
// bake saw the sun, is taken off where the cascades see a shadow the bake did not.
#ifdef SINEW_SHADOWS
#include "shadow.glsl"
#endif

in vec2 vUV;
in vec2 vLightmapUV;
in vec3 vWorldNormal;

uniform int uLightmapPass;
uniform sampler2D uBase;
uniform sampler2D uLightmap;
uniform sampler2D uSunVisibility;
uniform vec4 uColor;
uniform int uUseTexture;
uniform int uGround;
uniform vec3 uSunIrradiance;
uniform vec3 uSunDirection;  // from the sun into the scene

out vec4 fragColor;

vec3 baked_light() {
    vec3 light = texture(uLightmap, vLightmapUV).rgb;
#ifdef SINEW_SHADOWS
    float baked = texture(uSunVisibility, vLightmapUV).r;
    float cosine = max(dot(normalize(vWorldNormal), -uSunDirection), 0.0);
    light = max(light - uSunIrradiance * cosine * baked * (1.0 - shadow_visibility()), vec3(0.0));
#endif
    return light;
}

void main() {
    vec4 base = uColor;
    if (uUseTexture != 0) base *= texture(uBase, vUV);
    if (uLightmapPass == 0) {
        fragColor = base;
    } else if (uLightmapPass == 1) {
        fragColor = vec4(baked_light(), 1.0);
    } else if (uLightmapPass == 2) {
        fragColor = vec4(base.rgb * baked_light(), base.a);
    } else if (uLightmapPass == 3) {
        fragColor = vec4(texture(uSunVisibility, vLightmapUV).r, float(uGround), 0.0, 1.0);
    } else {
#ifdef SINEW_SHADOWS
        fragColor = vec4(shadow_visibility(), float(uGround), 0.0, 1.0);
#else
        fragColor = vec4(1.0, float(uGround), 0.0, 1.0);
#endif
    }
}
