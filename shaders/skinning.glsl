// Linear blend skinning with 4 joints and 4 weights per vertex, shared by the lit pass and
// every depth pass so shadows move with the mesh.
//
// The palette is one uniform array, uploaded with a single glUniform4fv per draw: each joint
// is an affine 3x4 matrix stored as its three rows (3 vec4), so
//   p' = vec3(dot(row0, p), dot(row1, p), dot(row2, p)),  p = vec4(position, 1).
// SINEW_MAX_JOINTS is defined by the engine from GL_MAX_VERTEX_UNIFORM_COMPONENTS.
#ifndef SINEW_MAX_JOINTS
#define SINEW_MAX_JOINTS 64
#endif

layout(location = 3) in uvec4 aJoints;
layout(location = 4) in vec4 aWeights;

uniform vec4 uPalette[SINEW_MAX_JOINTS * 3];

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
