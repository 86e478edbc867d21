#include <sinew/engine/transform.hpp>
#include <sinew/animation/error.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <string>

namespace sinew::engine {

glm::mat4 Transform::matrix() const {
    return glm::scale(glm::translate(glm::mat4(1.0f), translation) * glm::mat4_cast(rotation), scale);
}

int TransformTree::add(int parent, const Transform& local) {
    if (parent != no_parent && (parent < 0 || parent >= size()))
        throw Error("transform: parent " + std::to_string(parent) + " does not exist yet");
    parents_.push_back(parent);
    locals_.push_back(local);
    worlds_.push_back(glm::mat4(1.0f));
    return size() - 1;
}

void TransformTree::update() {
    for (std::size_t i = 0; i < locals_.size(); ++i) {
        const glm::mat4 local = locals_[i].matrix();
        worlds_[i] = parents_[i] == no_parent ? local : worlds_[std::size_t(parents_[i])] * local;
    }
}

}  // namespace sinew::engine
