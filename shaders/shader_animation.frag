// The color texture scrolls with uTime; the mask cuts holes with discard, as the handbook
// does for grass, so the far faces of the cube show through. Those are seen from inside
// (back faces) and tinted blue so a test can tell them from the front faces.
in vec3 vPosViewSpace;
in vec3 vNormalViewSpace;
in vec2 vUV;

uniform float uTime;
uniform vec2 uScrollSpeed;
uniform sampler2D uTexture;
uniform sampler2D uMask;

out vec4 fragColor;

void main() {
    if (texture(uMask, vUV).r < 0.5) {
        discard;
    }
    vec4 color = texture(uTexture, vUV + uScrollSpeed * uTime);
    float facing = abs(normalize(vNormalViewSpace).z);
    if (gl_FrontFacing) {
        fragColor = vec4(color.rgb * (0.35 + 0.65 * facing), 1.0);
    } else {
        fragColor = vec4(color.rgb * vec3(0.25, 0.35, 0.9), 1.0);
    }
}
