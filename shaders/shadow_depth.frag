// Depth only: no colour attachment (glDrawBuffers(GL_NONE)); GLSL ES still needs a main.
void main() {}
