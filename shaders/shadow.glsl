// Cascaded shadow sampling, the fragment half: the vertex stage calls shadow_vertex()
// (shadow_vertex.glsl), which writes each cascade's texture coordinates, vShadowCoords. The
// C++ side (sinew/shadows/shadow_uniforms.hpp, set_shadow_uniforms) sets every uniform of both
// halves from a CascadeSet and binds the array.
//
//   uShadowMap              sampler2DArrayShadow, a layer per cascade, compare LEQUAL
//   uShadowDepthRange       view depths the cascades cover: splits[0], splits[count]
//   uShadowBlendStarts[i]   i >= 1: the view depth where the band into cascade i starts
//   uShadowBlendWidths[i]     (cascade i covers [splits[i], splits[i+1])), and its width
//   uShadowTexelSize        1 / resolution (texture space)
//   uShadowCascadeColors[i] the cascade tints (red, green, blue, yellow, ...)
//
// SINEW_SHADOW_CASCADES (shadows::shadow_defines) is the most cascades the program reads; a
// set with more reads its last compiled cascade beyond that one's slice (lit outside its map).
// Positions outside a cascade's map, or outside the split range, read as lit: GLES 3.0 has no
// border colour, and clamp-to-edge would smear the edge texels' shadow outward.
//
// Cost: one lookup a pixel. The blend band is dithered rather than mixed: a pixel in the band
// reads this cascade or the next, the next for a share of the pixels that grows from 0 to 1
// across the band, by a fixed per-pixel threshold. A mix would pay two lookups wherever both
// sides of the branch run, which is every pixel on llvmpipe and every mixed warp on a GPU.
// For the same reason the code avoids data-dependent branches and indexing (a per-pixel index
// into a uniform array is a gather on llvmpipe), and the count and the PCF kernel are compiled
// in: SINEW_SHADOW_PCF_RADIUS 0 (the default) is the one hardware 2x2 tap, r is (2r+1)^2 of
// them. A loop over a uniform count costs llvmpipe more than the lookup itself.
#ifndef SINEW_SHADOW_CASCADES
#define SINEW_SHADOW_CASCADES 8
#endif
#ifndef SINEW_SHADOW_PCF_RADIUS
#define SINEW_SHADOW_PCF_RADIUS 0
#endif

uniform highp sampler2DArrayShadow uShadowMap;
uniform vec2 uShadowDepthRange;
uniform float uShadowBlendStarts[SINEW_SHADOW_CASCADES];
uniform float uShadowBlendWidths[SINEW_SHADOW_CASCADES];
uniform float uShadowTexelSize;
uniform vec3 uShadowCascadeColors[SINEW_SHADOW_CASCADES];

in vec3 vShadowCoords[SINEW_SHADOW_CASCADES];

// The cascade a pixel reads. Cascade i covers view depths (the positive distance along the
// camera's forward) [splits[i], splits[i+1]); in the blend band at its far end a pixel reads
// the next cascade instead once the band's share passes the pixel's dither threshold. -1
// outside [splits[0], splits[count]) (read as lit). The loop has a constant count and unrolls;
// the CPU sets the bands past the last cascade out of reach.
int shadow_cascade_read(float view_depth) {
    // Interleaved gradient noise (Jimenez 2014): a threshold in [0, 1) per pixel, even in 2D.
    float threshold = fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
    int cascade = 0;
    for (int i = 1; i < SINEW_SHADOW_CASCADES; ++i)
        cascade += view_depth >= uShadowBlendStarts[i] + uShadowBlendWidths[i] * threshold ? 1 : 0;
    bool covered = view_depth >= uShadowDepthRange.x && view_depth < uShadowDepthRange.y;
    return covered ? cascade : -1;
}

vec3 shadow_cascade_color(int cascade) {
    return cascade < 0 ? vec3(1.0) : uShadowCascadeColors[cascade];
}

// 1 lit, 0 in shadow; view_depth as for shadow_cascade_read.
float shadow_visibility(float view_depth) {
    int cascade = shadow_cascade_read(view_depth);
    // Picked with constant indices (the loop unrolls), not vShadowCoords[cascade].
    vec3 t = vShadowCoords[0];
    for (int i = 1; i < SINEW_SHADOW_CASCADES; ++i)
        t = cascade == i ? vShadowCoords[i] : t;
    float layer = float(max(cascade, 0));
#if SINEW_SHADOW_PCF_RADIUS == 0
    float visibility = texture(uShadowMap, vec4(t.xy, layer, t.z));
#else
    float sum = 0.0;
    for (int y = -SINEW_SHADOW_PCF_RADIUS; y <= SINEW_SHADOW_PCF_RADIUS; ++y) {
        for (int x = -SINEW_SHADOW_PCF_RADIUS; x <= SINEW_SHADOW_PCF_RADIUS; ++x) {
            vec2 uv = t.xy + vec2(float(x), float(y)) * uShadowTexelSize;
            sum += texture(uShadowMap, vec4(uv, layer, t.z));
        }
    }
    float visibility = sum / float((2 * SINEW_SHADOW_PCF_RADIUS + 1) * (2 * SINEW_SHADOW_PCF_RADIUS + 1));
#endif
    bool inside = cascade >= 0 && all(greaterThanEqual(t.xy, vec2(0.0))) && all(lessThanEqual(t, vec3(1.0)));
    return inside ? visibility : 1.0;
}
