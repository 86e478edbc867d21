// With SINEW_SHADOWS the cascaded shadow map darkens the diffuse and specular terms (ambient
// stays), and SINEW_SHOW_CASCADES tints each pixel by the cascade it reads (--show cascades):
// a define rather than a uniform, since a uniform branch still costs both sides on llvmpipe.
#include "phong.glsl"
#ifdef SINEW_SHADOWS
#include "shadow.glsl"
#endif

in vec3 vPosViewSpace;
in vec3 vNormalViewSpace;
in vec2 vUV;

uniform vec3 uLightPosViewSpace;
uniform vec4 uColor;
uniform vec3 uEmissive;
uniform float uAmbient;
uniform float uDiffuse;
uniform float uSpecular;
uniform float uShininess;
uniform bool uUseTexture;
uniform sampler2D uTexture;

out vec4 fragColor;

void main() {
    vec4 base = uColor;
    if (uUseTexture) {
        base *= texture(uTexture, vUV);
    }
    float direct = phong_light(vNormalViewSpace, vPosViewSpace, uLightPosViewSpace,
                               0.0, uDiffuse, uSpecular, uShininess);
    vec3 tint = vec3(1.0);
#ifdef SINEW_SHADOWS
    direct *= shadow_visibility();
#ifdef SINEW_SHOW_CASCADES
    tint = mix(vec3(1.0), shadow_cascade_color(shadow_cascade_read()), 0.55);
#endif
#ifdef SINEW_SHOW_TEXEL_DENSITY
    int density_cascade = shadow_cascade_read();
    vec3 density = density_cascade < 0 ? vec3(0.6) : shadow_density_color(shadow_texels_per_pixel(density_cascade));
    tint = mix(vec3(1.0), density, 0.7);
#endif
#endif
    fragColor = vec4(base.rgb * (uAmbient + direct) * tint + uEmissive, base.a);
}
