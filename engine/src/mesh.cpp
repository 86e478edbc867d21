#include <sinew/engine/mesh.hpp>

#include <epoxy/gl.h>

namespace sinew::engine {

Mesh::Mesh(std::span<const std::byte> vertices, GLsizei stride, std::span<const VertexAttribute> attributes,
           std::span<const std::uint32_t> indices, GLenum primitive)
    : vao_(make_vertex_array()),
      vertices_(make_buffer()),
      indices_(make_buffer()),
      index_count_(GLsizei(indices.size())),
      primitive_(primitive) {
    glBindVertexArray(vao_.get());
    glBindBuffer(GL_ARRAY_BUFFER, vertices_.get());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size()), vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_.get());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size_bytes()), indices.data(), GL_STATIC_DRAW);
    for (const auto& a : attributes) {
        glEnableVertexAttribArray(a.location);
        const void* offset = reinterpret_cast<const void*>(a.offset);
        if (a.integer)
            glVertexAttribIPointer(a.location, a.components, a.type, stride, offset);
        else
            glVertexAttribPointer(a.location, a.components, a.type, a.normalized ? GL_TRUE : GL_FALSE, stride, offset);
    }
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void Mesh::draw() const {
    if (!vao_) return;  // an empty or moved-from mesh draws nothing
    glBindVertexArray(vao_.get());
    glDrawElements(primitive_, index_count_, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
}

Mesh upload(const MeshData& data) {
    const VertexAttribute attributes[] = {
        {attribute::position, 3, GL_FLOAT, offsetof(StaticVertex, position)},
        {attribute::normal, 3, GL_FLOAT, offsetof(StaticVertex, normal)},
        {attribute::uv, 2, GL_FLOAT, offsetof(StaticVertex, uv)},
    };
    return Mesh(std::as_bytes(std::span(data.vertices)), sizeof(StaticVertex), attributes, data.indices);
}

}  // namespace sinew::engine
