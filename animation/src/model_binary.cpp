#include <sinew/animation/error.hpp>
#include <sinew/animation/model_binary.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace sinew::animation {

static_assert(std::endian::native == std::endian::little, "model_binary writes the host's little-endian bytes");

namespace {

constexpr char magic[8] = {'S', 'I', 'N', 'E', 'W', 'M', 'D', 'L'};
constexpr std::size_t header_size = 8 + 4 + 8 + 8;

std::uint64_t fnv1a(std::span<const std::uint8_t> bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::uint8_t b : bytes) h = (h ^ b) * 0x100000001b3ull;
    return h;
}

class Writer {
public:
    std::vector<std::uint8_t> bytes;

    template <class T>
    void put(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
        bytes.insert(bytes.end(), p, p + sizeof(T));
    }
    template <class T>
    void array(std::span<const T> values) {
        static_assert(std::is_trivially_copyable_v<T>);
        put(std::uint32_t(values.size()));
        const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
        bytes.insert(bytes.end(), p, p + values.size_bytes());
    }
    template <class T>
    void array(const std::vector<T>& values) { array(std::span<const T>(values)); }
    void string(const std::string& s) { array(std::span<const char>(s.data(), s.size())); }
    void strings(std::span<const std::string> list) {
        put(std::uint32_t(list.size()));
        for (const std::string& s : list) string(s);
    }
};

class Reader {
public:
    Reader(std::span<const std::uint8_t> bytes, const std::string& where) : bytes_(bytes), where_(where) {}

    [[noreturn]] void fail(const std::string& what) const { throw Error(where_ + ": model data: " + what); }

    template <class T>
    T get(const char* what) {
        static_assert(std::is_trivially_copyable_v<T>);
        if (bytes_.size() - at_ < sizeof(T)) fail(std::string("ends inside ") + what);
        T value;
        std::memcpy(&value, bytes_.data() + at_, sizeof(T));
        at_ += sizeof(T);
        return value;
    }
    std::uint32_t count(const char* what, std::size_t element_size) {
        const auto n = get<std::uint32_t>(what);
        if (element_size && n > (bytes_.size() - at_) / element_size)
            fail(std::string(what) + ": " + std::to_string(n) + " elements, more than the bytes left hold");
        if (!element_size && n > bytes_.size() - at_) fail(std::string(what) + ": more elements than bytes left");
        return n;
    }
    template <class T>
    std::vector<T> array(const char* what) {
        const std::uint32_t n = count(what, sizeof(T));
        std::vector<T> out(n);
        if (n) std::memcpy(out.data(), bytes_.data() + at_, std::size_t(n) * sizeof(T));
        at_ += std::size_t(n) * sizeof(T);
        return out;
    }
    std::string string(const char* what) {
        const std::vector<char> chars = array<char>(what);
        return std::string(chars.begin(), chars.end());
    }
    std::vector<std::string> strings(const char* what) {
        const std::uint32_t n = count(what, 4);
        std::vector<std::string> out;
        out.reserve(n);
        for (std::uint32_t i = 0; i < n; ++i) out.push_back(string(what));
        return out;
    }
    bool done() const { return at_ == bytes_.size(); }

private:
    std::span<const std::uint8_t> bytes_;
    std::size_t at_ = 0;
    const std::string& where_;
};

template <class V>
void put_track(Writer& w, const TrackView<V>& track) {
    w.put(std::uint8_t(track.interpolation));
    w.array(track.times);
    w.array(track.values);
}

template <class T>
bool finite_all(const std::vector<T>& values) {
    for (const T& v : values) {
        const float* p = reinterpret_cast<const float*>(&v);
        for (std::size_t i = 0; i < sizeof(T) / sizeof(float); ++i)
            if (!std::isfinite(p[i])) return false;
    }
    return true;
}

}  // namespace

std::vector<std::uint8_t> to_bytes(const Model& model) {
    Writer w;
    w.string(model.source);

    const Skeleton& s = model.skeleton;
    w.strings(s.names());
    w.array(s.parents());
    w.array(s.rest());
    w.array(s.inverse_bind());

    w.put(std::uint32_t(model.clips.size()));
    for (const Clip& clip : model.clips) {
        w.string(clip.name());
        w.put(clip.duration());
        w.put(std::uint32_t(clip.joint_count()));
        for (std::size_t j = 0; j < clip.joint_count(); ++j) {
            put_track(w, clip.translation(j));
            put_track(w, clip.rotation(j));
            put_track(w, clip.scale(j));
        }
    }

    w.put(std::uint32_t(model.meshes.size()));
    for (const SkinnedMesh& m : model.meshes) {
        w.string(m.name);
        w.put(m.node);
        w.put(m.material);
        w.array(m.positions);
        w.array(m.normals);
        w.array(m.uvs);
        w.array(m.joint_slots);
        w.array(m.weights);
        w.array(m.indices);
        w.array(m.joints);
        w.array(m.inverse_bind);
        w.put(std::int32_t(m.wide_influences));
        w.array(m.wide_joint_slots);
        w.array(m.wide_weights);
    }

    w.put(std::uint32_t(model.materials.size()));
    for (const Material& m : model.materials) {
        w.string(m.name);
        w.put(m.base_color);
        w.string(m.base_color_texture_written);
        w.string(m.base_color_texture);
        w.put(std::uint8_t(m.base_color_texture_found));
        w.put(m.embedded_texture);
    }

    w.put(std::uint32_t(model.textures.size()));
    for (const EmbeddedTexture& t : model.textures) {
        w.string(t.name);
        w.string(t.format);
        w.put(std::int32_t(t.width));
        w.put(std::int32_t(t.height));
        w.array(t.bytes);
    }
    w.strings(model.warnings);

    std::vector<std::uint8_t> out(magic, magic + 8);
    Writer header;
    header.put(model_binary_version);
    header.put(std::uint64_t(w.bytes.size()));
    header.put(fnv1a(w.bytes));
    out.insert(out.end(), header.bytes.begin(), header.bytes.end());
    out.insert(out.end(), w.bytes.begin(), w.bytes.end());
    return out;
}

Model model_from_bytes(std::span<const std::uint8_t> bytes, const std::string& where) {
    Reader h(bytes, where);
    if (bytes.size() < header_size || std::memcmp(bytes.data(), magic, 8) != 0)
        h.fail("not sinew model data (no SINEWMDL header)");
    (void)h.get<std::uint64_t>("the header");
    const auto version = h.get<std::uint32_t>("the header");
    if (version != model_binary_version)
        h.fail("version " + std::to_string(version) + ", this build reads " + std::to_string(model_binary_version));
    const auto size = h.get<std::uint64_t>("the header");
    const auto checksum = h.get<std::uint64_t>("the header");
    if (size != bytes.size() - header_size)
        h.fail(std::to_string(bytes.size() - header_size) + " payload bytes, the header says " + std::to_string(size));
    const std::span<const std::uint8_t> payload = bytes.subspan(header_size);
    if (fnv1a(payload) != checksum) h.fail("checksum mismatch (the data is damaged)");

    Reader r(payload, where);
    Model model;
    model.source = r.string("source");
    try {
        auto names = r.strings("joint names");
        auto parents = r.array<std::int32_t>("joint parents");
        auto rest = r.array<Transform>("rest pose");
        auto inverse_bind = r.array<glm::mat4>("inverse binds");
        if (!finite_all(rest) || !finite_all(inverse_bind)) r.fail("a rest transform or inverse bind is not finite");
        // The Skeleton checks sizes and that parents come first.
        model.skeleton = Skeleton(std::move(names), std::move(parents), std::move(rest), std::move(inverse_bind));

        const std::uint32_t clips = r.count("clips", 4);
        for (std::uint32_t c = 0; c < clips; ++c) {
            std::string name = r.string("clip name");
            const float duration = r.get<float>("clip duration");
            const auto joints = r.get<std::uint32_t>("clip joints");
            if (joints != model.skeleton.size())
                r.fail("clip " + std::to_string(c) + " has " + std::to_string(joints) + " joints, the skeleton " +
                       std::to_string(model.skeleton.size()));
            Clip clip(std::move(name), duration, joints);  // checks the duration
            for (std::uint32_t j = 0; j < joints; ++j) {
                for (int channel = 0; channel < 3; ++channel) {
                    const auto interpolation = r.get<std::uint8_t>("track");
                    if (interpolation > std::uint8_t(Interpolation::cubic))
                        r.fail("clip " + std::to_string(c) + " joint " + std::to_string(j) + ": interpolation " +
                               std::to_string(interpolation) + " is unknown");
                    const auto times = r.array<float>("key times");
                    // The Clip checks counts, order and finiteness, and normalises rotations.
                    if (channel == 1) {
                        const auto values = r.array<glm::quat>("rotation keys");
                        if (!times.empty()) clip.set_rotation(j, times, values, Interpolation(interpolation));
                        else if (!values.empty()) r.fail("rotation values without key times");
                    } else {
                        const auto values = r.array<glm::vec3>(channel == 0 ? "translation keys" : "scale keys");
                        if (times.empty() && !values.empty()) r.fail("values without key times");
                        if (times.empty()) continue;
                        if (channel == 0) clip.set_translation(j, times, values, Interpolation(interpolation));
                        else clip.set_scale(j, times, values, Interpolation(interpolation));
                    }
                }
            }
            model.clips.push_back(std::move(clip));
        }

        const std::uint32_t meshes = r.count("meshes", 4);
        for (std::uint32_t i = 0; i < meshes; ++i) {
            SkinnedMesh m;
            m.name = r.string("mesh name");
            m.node = r.get<std::int32_t>("mesh node");
            m.material = r.get<std::int32_t>("mesh material");
            m.positions = r.array<glm::vec3>("positions");
            m.normals = r.array<glm::vec3>("normals");
            m.uvs = r.array<glm::vec2>("uvs");
            m.joint_slots = r.array<glm::u16vec4>("joint slots");
            m.weights = r.array<glm::vec4>("weights");
            m.indices = r.array<std::uint32_t>("indices");
            m.joints = r.array<std::uint16_t>("palette joints");
            m.inverse_bind = r.array<glm::mat4>("palette inverse binds");
            m.wide_influences = r.get<std::int32_t>("wide influences");
            m.wide_joint_slots = r.array<std::uint16_t>("wide joint slots");
            m.wide_weights = r.array<float>("wide weights");
            const std::string mesh = "mesh " + std::to_string(i);
            const std::size_t n = m.positions.size();
            if (m.node < 0 || std::size_t(m.node) >= model.skeleton.size()) r.fail(mesh + ": node " + std::to_string(m.node) + " is not a joint");
            if (m.normals.size() != n || m.uvs.size() != n || m.joint_slots.size() != n || m.weights.size() != n)
                r.fail(mesh + ": vertex arrays of different lengths");
            if (m.indices.size() % 3) r.fail(mesh + ": " + std::to_string(m.indices.size()) + " indices, not triangles");
            for (std::uint32_t index : m.indices)
                if (index >= n) r.fail(mesh + " index " + std::to_string(index) + " is past its " + std::to_string(n) + " vertices");
            if (m.joints.size() != m.inverse_bind.size()) r.fail(mesh + ": palette joints and inverse binds differ in count");
            for (std::uint16_t j : m.joints)
                if (j >= model.skeleton.size()) r.fail(mesh + ": palette joint " + std::to_string(j) + " is not a joint");
            auto check_slot = [&](std::uint16_t slot) {
                if (slot >= std::max<std::size_t>(m.joints.size(), 1))
                    r.fail(mesh + ": palette slot " + std::to_string(slot) + " is past its " +
                           std::to_string(m.joints.size()) + " joints");
            };
            for (const glm::u16vec4& slots : m.joint_slots)
                for (int k = 0; k < 4; ++k) check_slot(slots[k]);
            const std::size_t wide = m.wide_influences == 0 ? 0 : std::size_t(m.wide_influences) * n;
            if ((m.wide_influences != 0 && (m.wide_influences < 5 || m.wide_influences > 8)) ||
                m.wide_joint_slots.size() != wide || m.wide_weights.size() != wide)
                r.fail(mesh + ": wide influences " + std::to_string(m.wide_influences) + " with " +
                       std::to_string(m.wide_joint_slots.size()) + " slots and " + std::to_string(m.wide_weights.size()) +
                       " weights for " + std::to_string(n) + " vertices");
            for (std::uint16_t slot : m.wide_joint_slots) check_slot(slot);
            if (!finite_all(m.positions) || !finite_all(m.normals) || !finite_all(m.uvs) || !finite_all(m.weights) ||
                !finite_all(m.wide_weights) || !finite_all(m.inverse_bind))
                r.fail(mesh + ": a value is not finite");
            model.meshes.push_back(std::move(m));
        }

        const std::uint32_t materials = r.count("materials", 4);
        for (std::uint32_t i = 0; i < materials; ++i) {
            Material m;
            m.name = r.string("material name");
            m.base_color = r.get<glm::vec4>("base color");
            m.base_color_texture_written = r.string("texture path");
            m.base_color_texture = r.string("texture path");
            m.base_color_texture_found = r.get<std::uint8_t>("texture found") != 0;
            m.embedded_texture = r.get<std::int32_t>("embedded texture");
            model.materials.push_back(std::move(m));
        }
        const std::uint32_t textures = r.count("textures", 4);
        for (std::uint32_t i = 0; i < textures; ++i) {
            EmbeddedTexture t;
            t.name = r.string("texture name");
            t.format = r.string("texture format");
            t.width = r.get<std::int32_t>("texture width");
            t.height = r.get<std::int32_t>("texture height");
            t.bytes = r.array<std::uint8_t>("texture bytes");
            if (t.width < 0 || t.height < 0 ||
                (t.width && std::uint64_t(t.width) * std::uint64_t(t.height) * 4 != t.bytes.size()))
                r.fail("texture " + std::to_string(i) + ": " + std::to_string(t.bytes.size()) + " bytes for " +
                       std::to_string(t.width) + "x" + std::to_string(t.height));
            model.textures.push_back(std::move(t));
        }
        model.warnings = r.strings("warnings");
        if (!r.done()) r.fail("bytes left after the model");
    } catch (const Error& e) {
        const std::string what = e.what();
        if (what.rfind(where + ": model data: ", 0) == 0) throw;
        r.fail(what);  // a Skeleton or Clip refused it; say where it came from
    }
    for (std::size_t i = 0; i < model.meshes.size(); ++i) {
        const SkinnedMesh& m = model.meshes[i];
        if (m.material < -1 || m.material >= std::int32_t(model.materials.size()))
            r.fail("mesh " + std::to_string(i) + ": material " + std::to_string(m.material) + " does not exist");
    }
    for (std::size_t i = 0; i < model.materials.size(); ++i)
        if (model.materials[i].embedded_texture < -1 ||
            model.materials[i].embedded_texture >= std::int32_t(model.textures.size()))
            r.fail("material " + std::to_string(i) + ": embedded texture " +
                   std::to_string(model.materials[i].embedded_texture) + " does not exist");
    return model;
}

}  // namespace sinew::animation
