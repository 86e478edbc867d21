#pragma once
// A mesh on the GPU: one interleaved vertex buffer, one index buffer, one vertex array.
#include <sinew/engine/geometry.hpp>
#include <sinew/engine/gl.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

namespace sinew::engine {

struct VertexAttribute {
    std::uint32_t location;
    std::int32_t components;
    std::uint32_t type;         // GL_FLOAT, GL_UNSIGNED_BYTE, GL_UNSIGNED_SHORT, ...
    std::size_t offset;  // bytes from the start of the vertex
    bool integer = false;     // glVertexAttribIPointer (joint indices)
    bool normalized = false;  // for integer data read as float
};

// Standard locations shared by every shader in shaders/.
namespace attribute {
constexpr std::uint32_t position = 0, normal = 1, uv = 2, joints = 3, weights = 4, color = 5;
}

class Mesh {
public:
    Mesh() = default;
    Mesh(std::span<const std::byte> vertices, std::int32_t stride, std::span<const VertexAttribute> attributes,
         std::span<const std::uint32_t> indices, std::uint32_t primitive = 0x0004 /* GL_TRIANGLES */);

    void draw() const;  // nothing for an empty or moved-from mesh
    std::int32_t index_count() const { return vao_ ? index_count_ : 0; }
    std::uint32_t vertex_array() const { return vao_.get(); }

private:
    VertexArrayHandle vao_;
    BufferHandle vertices_;
    BufferHandle indices_;
    std::int32_t index_count_ = 0;
    std::uint32_t primitive_ = 0x0004;
};

// Position, normal, UV at the standard locations.
Mesh upload(const MeshData& data);

}  // namespace sinew::engine
