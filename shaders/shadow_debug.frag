// One layer of the shadow-map array as grey: depth remapped from [uDepthLow, uDepthHigh] so
// the few values an orthographic light uses are visible. Needs compare mode off (set by C++).
in vec2 vUV;

uniform highp sampler2DArray uDepthLayers;
uniform float uLayer;
uniform float uDepthLow;
uniform float uDepthHigh;

out vec4 fragColor;

void main() {
    float depth = texture(uDepthLayers, vec3(vUV, uLayer)).r;
    float grey = clamp((depth - uDepthLow) / max(uDepthHigh - uDepthLow, 1e-6), 0.0, 1.0);
    fragColor = vec4(vec3(grey), 1.0);
}
