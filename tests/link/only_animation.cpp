// Links sinew::animation alone: a clip sampled, local-to-model, the palette. Its ldd must name no
// GL, EGL, GLFW, libepoxy or OpenImageIO (tests/link/check_links.sh).
#include <sinew/animation/animator.hpp>
#include <sinew/animation/palette.hpp>

#include <cstdio>

int main() {
    using namespace sinew::animation;
    Transform tip;
    tip.translation = {0.0f, 1.0f, 0.0f};
    Model model;
    model.skeleton = Skeleton({"root", "tip"}, {Skeleton::no_parent, 0}, {Transform{}, tip});
    Animator animator(model);
    animator.update({});
    std::printf("%zu joints, tip at y = %g\n", animator.models().size(), animator.models()[1][3][1]);
    return animator.models()[1][3][1] == 1.0f ? 0 : 1;
}
