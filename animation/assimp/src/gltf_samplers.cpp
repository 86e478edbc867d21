#include "gltf_samplers.hpp"

#include <sinew/animation/error.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace sinew::import::detail {

namespace {

using json = nlohmann::json;
using Bytes = std::vector<std::uint8_t>;

// Far more keys than any clip has, and few enough that count * stride cannot overflow and a
// file of a few bytes cannot ask for gigabytes (an accessor without bufferView is all zeros).
constexpr std::uint64_t max_count = std::uint64_t(1) << 24;

struct Reader {
    const std::string& path;
    json doc;
    Bytes glb_bin;
    bool is_glb = false;
    bool has_glb_bin = false;
    std::vector<std::optional<Bytes>> buffers;

    [[noreturn]] void fail(const std::string& what) const { throw Error("import: " + path + ": " + what); }

    const json& array_item(const char* array, std::uint64_t index, const std::string& who) const {
        auto it = doc.find(array);
        if (it == doc.end() || !it->is_array() || index >= it->size())
            fail(who + ": " + array + " " + std::to_string(index) + " does not exist");
        const json& item = (*it)[std::size_t(index)];
        if (!item.is_object()) fail(who + ": " + array + " " + std::to_string(index) + " is not an object");
        return item;
    }

    std::uint64_t uint_member(const json& object, const char* name, const std::string& who, bool required,
                              std::uint64_t fallback = 0) const {
        auto it = object.find(name);
        if (it == object.end()) {
            if (required) fail(who + ": '" + name + "' is missing");
            return fallback;
        }
        if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<std::int64_t>() >= 0))
            fail(who + ": '" + name + "' is not a whole number >= 0");
        return it->get<std::uint64_t>();
    }

    std::string string_member(const json& object, const char* name) const {
        auto it = object.find(name);
        return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
    }

    const Bytes& buffer(std::uint64_t index, const std::string& who);
    std::vector<float> read_accessor(std::uint64_t index, const char* type, bool normalized_ints_allowed,
                                     const std::string& who);
};

int base64_value(unsigned char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
}

std::optional<Bytes> decode_base64(std::string_view text) {
    Bytes out;
    out.reserve(text.size() / 4 * 3);
    std::uint32_t bits = 0;
    int count = 0;
    std::size_t i = 0;
    for (; i < text.size() && text[i] != '='; ++i) {
        int v = base64_value(static_cast<unsigned char>(text[i]));
        if (v < 0) return std::nullopt;
        bits = (bits << 6) | std::uint32_t(v);
        if (++count == 4) {
            out.push_back(std::uint8_t(bits >> 16));
            out.push_back(std::uint8_t(bits >> 8));
            out.push_back(std::uint8_t(bits));
            bits = 0;
            count = 0;
        }
    }
    for (; i < text.size(); ++i)
        if (text[i] != '=') return std::nullopt;
    if (count == 1) return std::nullopt;
    if (count == 2) out.push_back(std::uint8_t(bits >> 4));
    if (count == 3) {
        out.push_back(std::uint8_t(bits >> 10));
        out.push_back(std::uint8_t(bits >> 2));
    }
    return out;
}

std::string percent_decoded(const std::string& uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        auto hex = [](char c) {
            if (c >= '0' && c <= '9') return c - '0';
            if (c >= 'a' && c <= 'f') return c - 'a' + 10;
            if (c >= 'A' && c <= 'F') return c - 'A' + 10;
            return -1;
        };
        if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
            out.push_back(char(hex(uri[i + 1]) * 16 + hex(uri[i + 2])));
            i += 2;
        } else {
            out.push_back(uri[i]);
        }
    }
    return out;
}

std::optional<Bytes> read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::uint32_t le32(const std::uint8_t* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

const Bytes& Reader::buffer(std::uint64_t index, const std::string& who) {
    const json& b = array_item("buffers", index, who);
    if (buffers.size() <= index) buffers.resize(std::size_t(index) + 1);
    auto& slot = buffers[std::size_t(index)];
    if (slot) return *slot;
    const std::string where = who + ": buffer " + std::to_string(index);
    const std::uint64_t length = uint_member(b, "byteLength", where, true);
    std::string uri = string_member(b, "uri");
    Bytes data;
    if (uri.empty()) {
        if (!is_glb || index != 0 || !has_glb_bin) fail(where + " has no uri and the file carries no binary chunk");
        data = glb_bin;
    } else if (uri.rfind("data:", 0) == 0) {
        auto comma = uri.find(',');
        if (comma == std::string::npos || uri.substr(0, comma).find(";base64") == std::string::npos)
            fail(where + ": its data URI is not base64");
        auto decoded = decode_base64(std::string_view(uri).substr(comma + 1));
        if (!decoded) fail(where + ": its data URI is not valid base64");
        data = std::move(*decoded);
    } else {
        // Only the bytes the buffer says it has, and only from a regular file (a uri naming
        // /dev/zero or a fifo would never end).
        std::filesystem::path file = std::filesystem::path(path).parent_path() / percent_decoded(uri);
        std::error_code ec;
        const bool regular = std::filesystem::is_regular_file(file, ec);
        const std::uintmax_t size = regular ? std::filesystem::file_size(file, ec) : 0;
        if (!regular || ec) fail(where + ": cannot read '" + file.string() + "'");
        if (size < length)
            fail(where + " says " + std::to_string(length) + " bytes and '" + file.string() + "' holds " +
                 std::to_string(size));
        std::ifstream in(file, std::ios::binary);
        data.resize(std::size_t(length));
        if (!in.read(reinterpret_cast<char*>(data.data()), std::streamsize(length)))
            fail(where + ": cannot read '" + file.string() + "'");
    }
    if (data.size() < length)
        fail(where + " says " + std::to_string(length) + " bytes and holds " + std::to_string(data.size()));
    data.resize(std::size_t(length));
    slot = std::move(data);
    return *slot;
}

// The values of one accessor as floats, count x components, sparse substitution applied.
std::vector<float> Reader::read_accessor(std::uint64_t index, const char* type, bool normalized_ints_allowed,
                                         const std::string& who) {
    const std::string where = who + ": accessor " + std::to_string(index);
    const json& a = array_item("accessors", index, who);
    const std::string written_type = string_member(a, "type");
    if (written_type != type) fail(where + " is '" + written_type + "', not " + type);
    const std::size_t components = written_type == "SCALAR" ? 1 : written_type == "VEC3" ? 3 : 4;
    const std::uint64_t count = uint_member(a, "count", where, true);
    if (count > max_count) fail(where + " has " + std::to_string(count) + " elements, too many");
    const std::uint64_t component_type = uint_member(a, "componentType", where, true);
    auto it = a.find("normalized");
    const bool normalized = it != a.end() && it->is_boolean() && it->get<bool>();
    std::size_t component_size = 0;
    switch (component_type) {
    case 5126: component_size = 4; break;
    case 5120: case 5121: component_size = 1; break;
    case 5122: case 5123: component_size = 2; break;
    default: break;
    }
    if (component_size == 0 || (component_type != 5126 && !(normalized_ints_allowed && normalized)))
        fail(where + ": component type " + std::to_string(component_type) +
             (normalized_ints_allowed ? " is neither float nor a normalized integer" : " is not float"));
    const std::size_t element_size = component_size * components;

    auto decode = [&](const std::uint8_t* p) {
        switch (component_type) {
        case 5126: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        // glTF's normalized integers: c / max, and at least -1 for signed types.
        case 5120: return std::max(float(std::int8_t(*p)) / 127.0f, -1.0f);
        case 5121: return float(*p) / 255.0f;
        case 5122: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return std::max(float(v) / 32767.0f, -1.0f);
        }
        default: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return float(v) / 65535.0f;
        }
        }
    };

    // Where a bufferView's bytes for `n` elements start, checked against the view and buffer.
    auto view_bytes = [&](std::uint64_t view_index, std::uint64_t offset, std::uint64_t n, std::size_t elem,
                          bool strided, std::size_t& stride, const std::string& what) -> const std::uint8_t* {
        const json& view = array_item("bufferViews", view_index, what);
        const std::string view_where = what + ": bufferView " + std::to_string(view_index);
        const Bytes& data = buffer(uint_member(view, "buffer", view_where, true), view_where);
        const std::uint64_t view_offset = uint_member(view, "byteOffset", view_where, false);
        const std::uint64_t view_length = uint_member(view, "byteLength", view_where, true);
        stride = elem;
        if (strided) {
            const std::uint64_t written = uint_member(view, "byteStride", view_where, false, 0);
            if (written) {
                if (written < elem || written > 252) fail(view_where + ": byteStride " + std::to_string(written) +
                                                          " does not fit elements of " + std::to_string(elem) + " bytes");
                stride = std::size_t(written);
            }
        }
        if (view_offset > data.size() || view_length > data.size() - view_offset)
            fail(view_where + " reaches past the end of its buffer");
        const std::uint64_t need = n == 0 ? 0 : stride * (n - 1) + elem;
        if (offset > view_length || need > view_length - offset)
            fail(what + " needs " + std::to_string(need) + " bytes from offset " + std::to_string(offset) +
                 " of a bufferView of " + std::to_string(view_length));
        return data.data() + view_offset + offset;
    };

    // The bytes are checked before anything is allocated for them.
    const std::uint8_t* p = nullptr;
    std::size_t stride = 0;
    if (a.contains("bufferView"))
        p = view_bytes(uint_member(a, "bufferView", where, true), uint_member(a, "byteOffset", where, false), count,
                       element_size, true, stride, where);
    std::vector<float> out(std::size_t(count) * components, 0.0f);
    if (p) {
        for (std::uint64_t e = 0; e < count; ++e)
            for (std::size_t c = 0; c < components; ++c)
                out[std::size_t(e) * components + c] = decode(p + e * stride + c * component_size);
    }
    auto sparse = a.find("sparse");
    if (sparse != a.end()) {
        const std::string sparse_where = where + " (sparse)";
        if (!sparse->is_object()) fail(sparse_where + " is not an object");
        const std::uint64_t n = uint_member(*sparse, "count", sparse_where, true);
        if (n > count) fail(sparse_where + ": " + std::to_string(n) + " substitutions for " + std::to_string(count) +
                            " elements");
        auto indices = sparse->find("indices");
        auto values = sparse->find("values");
        if (indices == sparse->end() || !indices->is_object() || values == sparse->end() || !values->is_object())
            fail(sparse_where + ": 'indices' or 'values' is missing");
        const std::uint64_t index_type = uint_member(*indices, "componentType", sparse_where, true);
        const std::size_t index_size = index_type == 5121 ? 1 : index_type == 5123 ? 2 : index_type == 5125 ? 4 : 0;
        if (!index_size) fail(sparse_where + ": index component type " + std::to_string(index_type) + " is not unsigned");
        std::size_t sparse_stride = 0;
        const std::uint8_t* ip = view_bytes(uint_member(*indices, "bufferView", sparse_where, true),
                                            uint_member(*indices, "byteOffset", sparse_where, false), n, index_size,
                                            false, sparse_stride, sparse_where + " indices");
        const std::uint8_t* vp = view_bytes(uint_member(*values, "bufferView", sparse_where, true),
                                            uint_member(*values, "byteOffset", sparse_where, false), n, element_size,
                                            false, sparse_stride, sparse_where + " values");
        for (std::uint64_t s = 0; s < n; ++s) {
            std::uint64_t target = index_size == 1 ? ip[s] : index_size == 2 ? (ip[2 * s] | ip[2 * s + 1] << 8)
                                                                              : le32(ip + 4 * s);
            if (target >= count) fail(sparse_where + ": index " + std::to_string(target) + " is past the " +
                                      std::to_string(count) + " elements");
            for (std::size_t c = 0; c < components; ++c)
                out[std::size_t(target) * components + c] = decode(vp + s * element_size + c * component_size);
        }
    }
    return out;
}

}  // namespace

std::optional<GltfFile> read_gltf_animations(const std::string& path) {
    auto bytes = read_file(path);
    if (!bytes) throw Error("import: " + path + ": cannot read the file again for its animation samplers");
    Reader r{path, {}, {}, false, false, {}};
    std::string_view text(reinterpret_cast<const char*>(bytes->data()), bytes->size());
    if (bytes->size() >= 4 && le32(bytes->data()) == 0x46546C67u) {  // "glTF": binary container
        r.is_glb = true;
        if (bytes->size() < 20) r.fail("the GLB file is shorter than its header");
        const std::uint8_t* p = bytes->data();
        if (le32(p + 4) != 2) return std::nullopt;  // GLB version 1 is glTF 1
        const std::uint64_t total = std::min<std::uint64_t>(le32(p + 8), bytes->size());
        std::uint64_t at = 12;
        bool has_json = false;
        while (at + 8 <= total) {
            const std::uint64_t length = le32(p + at), type = le32(p + at + 4);
            if (length > total - at - 8) r.fail("GLB chunk at byte " + std::to_string(at) + " reaches past the file");
            if (!has_json) {
                if (type != 0x4E4F534Au) r.fail("the GLB file's first chunk is not JSON");
                text = std::string_view(reinterpret_cast<const char*>(p + at + 8), std::size_t(length));
                has_json = true;
            } else if (type == 0x004E4942u && !r.has_glb_bin) {
                r.glb_bin.assign(p + at + 8, p + at + 8 + length);
                r.has_glb_bin = true;
            }
            at += 8 + ((length + 3) & ~std::uint64_t(3));
        }
        if (!has_json) r.fail("the GLB file has no JSON chunk");
    }
    r.doc = json::parse(text, nullptr, false);
    if (r.doc.is_discarded() || !r.doc.is_object()) r.fail("the glTF JSON does not parse");
    auto asset = r.doc.find("asset");
    if (asset == r.doc.end() || !asset->is_object()) return std::nullopt;
    if (r.string_member(*asset, "version").rfind("2", 0) != 0) return std::nullopt;

    GltfFile file;
    try {
        auto nodes = r.doc.find("nodes");
        const std::size_t node_count = nodes != r.doc.end() && nodes->is_array() ? nodes->size() : 0;
        file.children.resize(node_count);
        for (std::size_t n = 0; n < node_count; ++n) {
            const json& node = (*nodes)[n];
            if (!node.is_object()) continue;
            auto children = node.find("children");
            if (children == node.end() || !children->is_array()) continue;
            for (const json& c : *children)
                if (c.is_number_unsigned() && c.get<std::uint64_t>() < node_count)
                    file.children[n].push_back(std::size_t(c.get<std::uint64_t>()));
        }
        const std::uint64_t scene_index = r.uint_member(r.doc, "scene", "the file", false, 0);
        auto scenes = r.doc.find("scenes");
        if (scenes != r.doc.end() && scenes->is_array() && scene_index < scenes->size()) {
            const json& scene = (*scenes)[std::size_t(scene_index)];
            auto roots = scene.is_object() ? scene.find("nodes") : scene.end();
            if (scene.is_object() && roots != scene.end() && roots->is_array())
                for (const json& n : *roots)
                    if (n.is_number_unsigned() && n.get<std::uint64_t>() < node_count)
                        file.scene_roots.push_back(std::size_t(n.get<std::uint64_t>()));
        }

        auto animations = r.doc.find("animations");
        if (animations == r.doc.end()) return file;
        if (!animations->is_array()) r.fail("'animations' is not an array");
        for (std::size_t a = 0; a < animations->size(); ++a) {
            const json& anim = (*animations)[a];
            GltfAnimation out;
            const std::string who = "animation " + std::to_string(a);
            if (!anim.is_object()) r.fail(who + " is not an object");
            out.name = r.string_member(anim, "name");
            auto channels = anim.find("channels");
            auto samplers = anim.find("samplers");
            if (channels == anim.end() || !channels->is_array() || samplers == anim.end() || !samplers->is_array())
                r.fail(who + ": 'channels' or 'samplers' is missing");
            for (std::size_t c = 0; c < channels->size(); ++c) {
                const json& channel = (*channels)[c];
                const std::string channel_who = who + " channel " + std::to_string(c);
                if (!channel.is_object()) r.fail(channel_who + " is not an object");
                auto target = channel.find("target");
                if (target == channel.end() || !target->is_object()) r.fail(channel_who + ": 'target' is missing");
                const std::string target_path = r.string_member(*target, "path");
                GltfTrack track;
                if (target_path == "translation") track.channel = animation::Channel::translation;
                else if (target_path == "rotation") track.channel = animation::Channel::rotation;
                else if (target_path == "scale") track.channel = animation::Channel::scale;
                else continue;  // morph weights (Assimp's morph animation) and extensions
                if (!target->contains("node")) continue;  // the spec allows a target without node
                track.node = std::size_t(r.uint_member(*target, "node", channel_who, true));
                if (track.node >= node_count) r.fail(channel_who + ": node " + std::to_string(track.node) + " does not exist");
                const std::uint64_t sampler_index = r.uint_member(channel, "sampler", channel_who, true);
                if (sampler_index >= samplers->size() || !(*samplers)[std::size_t(sampler_index)].is_object())
                    r.fail(channel_who + ": sampler " + std::to_string(sampler_index) + " does not exist");
                const json& sampler = (*samplers)[std::size_t(sampler_index)];
                const std::string sampler_who = who + " sampler " + std::to_string(sampler_index);
                const std::string interpolation =
                    sampler.contains("interpolation") ? r.string_member(sampler, "interpolation") : "LINEAR";
                if (interpolation == "LINEAR") track.interpolation = animation::Interpolation::linear;
                else if (interpolation == "STEP") track.interpolation = animation::Interpolation::step;
                else if (interpolation == "CUBICSPLINE") track.interpolation = animation::Interpolation::cubic;
                else r.fail(sampler_who + ": interpolation '" + interpolation + "' is not LINEAR, STEP or CUBICSPLINE");
                track.times = r.read_accessor(r.uint_member(sampler, "input", sampler_who, true), "SCALAR", false,
                                              sampler_who + " input");
                const bool rotation = track.channel == animation::Channel::rotation;
                const std::vector<float> values =
                    r.read_accessor(r.uint_member(sampler, "output", sampler_who, true), rotation ? "VEC4" : "VEC3",
                                    rotation, sampler_who + " output");
                const std::size_t per_key = track.interpolation == animation::Interpolation::cubic ? 3 : 1;
                const std::size_t components = rotation ? 4 : 3;
                if (values.size() != track.times.size() * per_key * components)
                    r.fail(sampler_who + ": " + std::to_string(values.size() / components) + " outputs for " +
                           std::to_string(track.times.size()) + " " + interpolation + " keys (" +
                           std::to_string(per_key) + " per key)");
                for (std::size_t i = 0; i < values.size(); i += components) {
                    if (rotation) track.rotations.emplace_back(values[i + 3], values[i], values[i + 1], values[i + 2]);
                    else track.vectors.emplace_back(values[i], values[i + 1], values[i + 2]);
                }
                out.tracks.push_back(std::move(track));
            }
            file.animations.push_back(std::move(out));
        }
    } catch (const json::exception& e) {
        r.fail(std::string("the glTF JSON: ") + e.what());
    }
    return file;
}

}  // namespace sinew::import::detail
