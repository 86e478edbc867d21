// Cascaded shadow sampling, the fragment half: the vertex stage calls shadow_vertex()
// (shadow_vertex.glsl), which writes each cascade's texture coordinates, vShadowCoords, and where
// the vertex lies in the blend bands and the shadowed range (vShadowBands, vShadowRange). The
// C++ side (sinew/shadows/shadow_uniforms.hpp, set_shadow_uniforms) sets every uniform of both
// halves from a CascadeSet and binds the array.
//
//   uShadowMap              sampler2DArrayShadow, a layer per cascade, compare LEQUAL
//   uShadowDepthRange       view depths the cascades cover: splits[0], splits[count]
//   uShadowBlendStarts[i]   i >= 1: the view depth where the band into cascade i starts
//   uShadowBlendWidths[i]     (cascade i covers [splits[i], splits[i+1])), and its width
//                           (these three read per vertex, by shadow_vertex.glsl)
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
// into a uniform array is a gather on llvmpipe), reads the band and range uniforms per vertex
// rather than per pixel (measured: picking among them per pixel costs more than among
// varyings), and the count and the PCF kernel are compiled
// in: SINEW_SHADOW_PCF_RADIUS 0 (the default) is the one hardware 2x2 tap, 1 is a 3x3-texel
// tent from four of them at half-texel offsets, r >= 2 is (2r+1)^2 of them. A loop over a uniform count costs llvmpipe more than the lookup itself.
#ifndef SINEW_SHADOW_CASCADES
#define SINEW_SHADOW_CASCADES 8
#endif
#ifndef SINEW_SHADOW_PCF_RADIUS
#define SINEW_SHADOW_PCF_RADIUS 0
#endif

uniform highp sampler2DArrayShadow uShadowMap;
uniform float uShadowTexelSize;
uniform vec3 uShadowCascadeColors[SINEW_SHADOW_CASCADES];

in vec3 vShadowCoords[SINEW_SHADOW_CASCADES];
in float vShadowBands[SINEW_SHADOW_CASCADES];
in vec2 vShadowRange;

#ifdef SINEW_SHADOW_PCSS
// Contact-hardening soft shadows (percentage-closer soft shadows, Fernando 2005) instead of the
// PCF kernel: a blocker search of 3x3 raw depths, the penumbra that the blockers' mean distance
// gives, then 3x3 hardware 2x2 taps spread over it. The same layers through a second sampler
// without compare (uShadowDepth: shadows::ShadowUniforms binds it with a nearest, no-compare
// sampler object one unit above uShadowMap).
//   uShadowLightSize      penumbra width (world) per world unit from blocker to receiver: the
//                         light's angular size, 2 tan(angle / 2)
//   uShadowPcss[i]        cascade i: x texture units per world unit across the map, y world
//                         units per unit of map depth
// The search and the filter stay within SINEW_PCSS_MAX_TEXELS of the pixel (the culling
// margin, receiver_margin_texels, holds them).
uniform highp sampler2DArray uShadowDepth;
uniform float uShadowLightSize;
uniform vec2 uShadowPcss[SINEW_SHADOW_CASCADES];
#define SINEW_PCSS_MAX_TEXELS 8.0

float shadow_pcss(vec3 t, float layer, vec2 k) {
    float most = SINEW_PCSS_MAX_TEXELS * uShadowTexelSize;
    // The widest penumbra: a blocker at the top of the light box (map depth 0).
    float search = clamp(uShadowLightSize * t.z * k.y * k.x, uShadowTexelSize, most);
    // The 3x3 patterns turned by a per-pixel angle (interleaved gradient noise): spread over
    // up to 8 texels, a fixed grid would print its dots into the penumbra; turned, they blend
    // into fine noise.
    float angle = 6.2831853 * fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
    mat2 turn = mat2(cos(angle), sin(angle), -sin(angle), cos(angle));
    float depth_sum = 0.0;
    float blockers = 0.0;
    for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
            float d = texture(uShadowDepth, vec3(t.xy + turn * vec2(float(x), float(y)) * search, layer)).r;
            float blocks = d < t.z ? 1.0 : 0.0;
            depth_sum += d * blocks;
            blockers += blocks;
        }
    }
    float blocker = blockers > 0.0 ? depth_sum / blockers : t.z;
    float radius = clamp(uShadowLightSize * (t.z - blocker) * k.y * k.x, 0.5 * uShadowTexelSize, most);
    float sum = 0.0;
    for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
            sum += texture(uShadowMap, vec4(t.xy + turn * vec2(float(x), float(y)) * radius, layer, t.z));
        }
    }
    return blockers > 0.0 ? sum / 9.0 : 1.0;
}
#endif

// The cascade a pixel reads. Cascade i covers view depths (the positive distance along the
// camera's forward) [splits[i], splits[i+1]); in the blend band at its far end a pixel reads
// the next cascade instead once the band's share passes the pixel's dither threshold. -1
// outside [splits[0], splits[count]) (read as lit). The loop has a constant count and unrolls;
// the CPU sets the bands past the last cascade out of reach.
int shadow_cascade_read() {
    // Interleaved gradient noise (Jimenez 2014): a threshold in [0, 1) per pixel, even in 2D.
    float threshold = fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
    int cascade = 0;
    for (int i = 1; i < SINEW_SHADOW_CASCADES; ++i)
        cascade += vShadowBands[i] >= threshold ? 1 : 0;
    bool covered = vShadowRange.x >= 0.0 && vShadowRange.y > 0.0;
    return covered ? cascade : -1;
}

// Shadow texels per screen pixel where this pixel reads its cascade (--show texel-density): the
// square root of the texel area one pixel covers, from the derivatives of that cascade's own
// coordinates (smooth, unlike the picked ones, which jump where the dithered band switches).
float shadow_texels_per_pixel(int cascade) {
    vec2 dx = dFdx(vShadowCoords[0].xy), dy = dFdy(vShadowCoords[0].xy);
    for (int i = 1; i < SINEW_SHADOW_CASCADES; ++i) {
        vec2 ix = dFdx(vShadowCoords[i].xy), iy = dFdy(vShadowCoords[i].xy);
        dx = cascade == i ? ix : dx;
        dy = cascade == i ? iy : dy;
    }
    return sqrt(abs(dx.x * dy.y - dx.y * dy.x)) / uShadowTexelSize;
}

// The ramp of shadows::texel_density_color: log2 of texels per pixel, -3 red .. 0 green .. 3 blue.
vec3 shadow_density_color(float texels_per_pixel) {
    float u = (clamp(log2(max(texels_per_pixel, 1e-30)), -3.0, 3.0) + 3.0) / 1.5;
    vec3 c = mix(vec3(1.0, 0.15, 0.1), vec3(1.0, 0.6, 0.1), clamp(u, 0.0, 1.0));
    c = mix(c, vec3(0.2, 0.9, 0.3), clamp(u - 1.0, 0.0, 1.0));
    c = mix(c, vec3(0.2, 0.8, 1.0), clamp(u - 2.0, 0.0, 1.0));
    return mix(c, vec3(0.3, 0.35, 1.0), clamp(u - 3.0, 0.0, 1.0));
}

vec3 shadow_cascade_color(int cascade) {
    return cascade < 0 ? vec3(1.0) : uShadowCascadeColors[cascade];
}

// 1 lit, 0 in shadow.
float shadow_visibility() {
    int cascade = shadow_cascade_read();
    // Picked with constant indices (the loop unrolls), not vShadowCoords[cascade].
    vec3 t = vShadowCoords[0];
    for (int i = 1; i < SINEW_SHADOW_CASCADES; ++i)
        t = cascade == i ? vShadowCoords[i] : t;
    float layer = float(max(cascade, 0));
#if defined(SINEW_SHADOW_PCSS)
    vec2 k = uShadowPcss[0];
    for (int i = 1; i < SINEW_SHADOW_CASCADES; ++i)
        k = cascade == i ? uShadowPcss[i] : k;
    float visibility = shadow_pcss(t, layer, k);
#elif SINEW_SHADOW_PCF_RADIUS == 0
    float visibility = texture(uShadowMap, vec4(t.xy, layer, t.z));
#elif SINEW_SHADOW_PCF_RADIUS == 1
    // 3x3 texels from four hardware 2x2 taps half a texel off centre: each tap is a bilinear
    // compare over 2x2 texels, so together they weigh the 3x3 around the point as a tent
    // (1 2 1 by 1 2 1, shifting smoothly with the sub-texel position), for 4 lookups, not 9.
    vec2 h = vec2(0.5 * uShadowTexelSize);
    float visibility = 0.25 * (texture(uShadowMap, vec4(t.xy + vec2(-h.x, -h.y), layer, t.z)) +
                               texture(uShadowMap, vec4(t.xy + vec2(h.x, -h.y), layer, t.z)) +
                               texture(uShadowMap, vec4(t.xy + vec2(-h.x, h.y), layer, t.z)) +
                               texture(uShadowMap, vec4(t.xy + vec2(h.x, h.y), layer, t.z)));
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
