// Skinning with 4 joints and 4 weights per vertex, shared by the lit pass and every depth pass
// so shadows move with the mesh: linear blend, or dual quaternions with SINEW_SKINNING_DQ.
// Either way skin_matrix() blends the vertex's joints, skin_position() and skin_normal() apply
// the blend.
//
// The palette is one uniform array, uploaded with a single glUniform4fv per draw, 3 vec4 a
// joint. Linear: an affine 3x4 matrix stored as its three rows, so
//   p' = vec3(dot(row0, p), dot(row1, p), dot(row2, p)),  p = vec4(position, 1).
// Dual quaternions: real (x, y, z, w), dual (x, y, z, w), (scale, 0) (animation::DualQuat).
// SINEW_MAX_JOINTS is defined by the engine from GL_MAX_VERTEX_UNIFORM_COMPONENTS.
#ifndef SINEW_MAX_JOINTS
#define SINEW_MAX_JOINTS 64
#endif

layout(location = 3) in uvec4 aJoints;
layout(location = 4) in vec4 aWeights;

uniform vec4 uPalette[SINEW_MAX_JOINTS * 3];

#ifndef SINEW_SKINNING_DQ
struct SkinMatrix {
    vec4 row0;
    vec4 row1;
    vec4 row2;
};

SkinMatrix skin_matrix() {
    SkinMatrix m;
    m.row0 = vec4(0.0);
    m.row1 = vec4(0.0);
    m.row2 = vec4(0.0);
    for (int i = 0; i < 4; ++i) {
        int base = int(aJoints[i]) * 3;
        float w = aWeights[i];
        m.row0 += w * uPalette[base];
        m.row1 += w * uPalette[base + 1];
        m.row2 += w * uPalette[base + 2];
    }
    return m;
}

vec3 skin_position(SkinMatrix m, vec3 position) {
    vec4 p = vec4(position, 1.0);
    return vec3(dot(m.row0, p), dot(m.row1, p), dot(m.row2, p));
}

// The normal through the cofactor of the blended 3x3 (its inverse transpose times the
// determinant): right under non-uniform scale too, as the CPU reference does it.
vec3 skin_normal(SkinMatrix m, vec3 normal) {
    vec3 c0 = vec3(m.row0.x, m.row1.x, m.row2.x);
    vec3 c1 = vec3(m.row0.y, m.row1.y, m.row2.y);
    vec3 c2 = vec3(m.row0.z, m.row1.z, m.row2.z);
    vec3 n = normal.x * cross(c1, c2) + normal.y * cross(c2, c0) + normal.z * cross(c0, c1);
    float det = dot(c0, cross(c1, c2));
    return normalize(det < 0.0 ? -n : n);
}

#else

// The CPU reference's steps (animation::SkinningJob, dual_quaternion): each real part flipped
// to the hemisphere of the first joint's (the short way round), real and dual parts blended and
// divided by the blended real part's length; the per-axis scales (bind space, applied before
// the rigid motion) blended with the weights as they are.
struct SkinMatrix {
    vec4 real;
    vec4 dual;
    vec3 scale;
};

SkinMatrix skin_matrix() {
    SkinMatrix m;
    m.real = vec4(0.0);
    m.dual = vec4(0.0);
    m.scale = vec3(0.0);
    vec4 first = uPalette[int(aJoints[0]) * 3];
    for (int i = 0; i < 4; ++i) {
        int base = int(aJoints[i]) * 3;
        float w = aWeights[i];
        vec4 real = uPalette[base];
        float signed_w = dot(first, real) < 0.0 ? -w : w;
        m.real += signed_w * real;
        m.dual += signed_w * uPalette[base + 1];
        m.scale += w * uPalette[base + 2].xyz;
    }
    float len = length(m.real);
    if (!(len > 0.0)) {
        m.real = vec4(0.0, 0.0, 0.0, 1.0);
        m.dual = vec4(0.0);
        len = 1.0;
    }
    m.real /= len;
    m.dual /= len;
    return m;
}

vec3 skin_rotate(SkinMatrix m, vec3 v) {
    return v + 2.0 * cross(m.real.xyz, cross(m.real.xyz, v) + m.real.w * v);
}

vec3 skin_position(SkinMatrix m, vec3 position) {
    // The translation 2 (dual * conjugate(real)).xyz, written out.
    vec3 move = 2.0 * (m.real.w * m.dual.xyz - m.dual.w * m.real.xyz + cross(m.real.xyz, m.dual.xyz));
    return skin_rotate(m, m.scale * position) + move;
}

// Through the blended scale's cofactor (its inverse transpose up to length, sign-corrected where
// it mirrors), then the rotation.
vec3 skin_normal(SkinMatrix m, vec3 normal) {
    vec3 s = m.scale;
    vec3 c = vec3(s.y * s.z, s.x * s.z, s.x * s.y) * normal;
    return normalize(skin_rotate(m, s.x * s.y * s.z < 0.0 ? -c : c));
}

#endif
