#include "phong.glsl"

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
    float light = phong_light(vNormalViewSpace, vPosViewSpace, uLightPosViewSpace,
                              uAmbient, uDiffuse, uSpecular, uShininess);
    fragColor = vec4(base.rgb * light + uEmissive, base.a);
}
