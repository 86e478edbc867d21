// The handbook's attribute/varying example, in GLSL 3.30 / ES 3.00 form
// (the handbook writes `aTriangleCoord` where it declared `aPointCoord`; fixed here).
layout(location = 0) in vec4 aPointCoord;
layout(location = 1) in vec3 aColor;
uniform mat4 uModelViewProjection;
out vec3 vColor;

void main() {
    gl_Position = uModelViewProjection * aPointCoord;
    vColor = aColor;
}
