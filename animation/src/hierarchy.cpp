#include <sinew/animation/hierarchy.hpp>

#include "simd4.hpp"
#include "wide.hpp"

#include <algorithm>
#include <cstddef>
#include <type_traits>

namespace sinew::animation {

namespace {

using simd::Affine4;
using simd::f4;

static_assert(sizeof(Transform) == 40 && offsetof(Transform, rotation) == 12 && offsetof(Transform, scale) == 28,
              "compose4 reads a Transform as 10 floats: t.xyz, q.xyzw, s.xyz");

// T * R * S of 4 joints at once, kept in lanes: the transforms are transposed into x, y, z, w
// lanes and the 9 rotation-scale entries computed for the 4 joints together (detail::compose's
// arithmetic). m[c][r] is column c, row r of the 4 matrices (lane i: joint i); column 3 is the
// translation.
struct Local4 {
    f4 m[4][3];
};

SINEW_SIMD_INLINE Local4 compose4(const Transform& t0, const Transform& t1, const Transform& t2, const Transform& t3) {
    const float* f0 = &t0.translation.x;
    const float* f1 = &t1.translation.x;
    const float* f2 = &t2.translation.x;
    const float* f3 = &t3.translation.x;
    f4 tx = simd::load4(f0), ty = simd::load4(f1), tz = simd::load4(f2), qx = simd::load4(f3);
    simd::transpose(tx, ty, tz, qx);
    f4 qy = simd::load4(f0 + 4), qz = simd::load4(f1 + 4), qw = simd::load4(f2 + 4), sx = simd::load4(f3 + 4);
    simd::transpose(qy, qz, qw, sx);
    f4 c0 = simd::load4(f0 + 6), c1 = simd::load4(f1 + 6), sy = simd::load4(f2 + 6), sz = simd::load4(f3 + 6);
    simd::transpose(c0, c1, sy, sz);
    const f4 one = simd::splat(1.0f), two = simd::splat(2.0f);
    const f4 xx = qx * qx, yy = qy * qy, zz = qz * qz;
    const f4 xy = qx * qy, xz = qx * qz, yz = qy * qz;
    const f4 wx = qw * qx, wy = qw * qy, wz = qw * qz;
    return {{{(one - two * (yy + zz)) * sx, (two * (xy + wz)) * sx, (two * (xz - wy)) * sx},
             {(two * (xy - wz)) * sy, (one - two * (xx + zz)) * sy, (two * (yz + wx)) * sy},
             {(two * (xz + wy)) * sz, (two * (yz - wx)) * sz, (one - two * (xx + yy)) * sz},
             {tx, ty, tz}}};
}

template <int i>
SINEW_SIMD_INLINE f4 lane(const f4& v) {
    return __builtin_shufflevector(v, v, i, i, i, i);
}

// The 4 composed locals, ready to multiply: on the baseline their entries are broadcast from
// the lanes they were computed in (never transposed back into columns: the pass is bound by
// shuffles); with AVX2 they go through a stack copy and are broadcast from memory, on the load
// ports, and the multiply-adds fuse (wide.hpp). Either way every joint, whichever lane it
// took, gets the same bits.
template <bool Wide>
struct Block {
    struct Empty {};
    [[no_unique_address]] std::conditional_t<Wide, Empty, Local4> local;
    alignas(16) float spill[Wide ? 48 : 1];

    SINEW_SIMD_INLINE explicit Block(const Local4& l) {
        if constexpr (!Wide) {
            local = l;
        } else {
            for (int k = 0; k < 4; ++k)
                for (int r = 0; r < 3; ++r) simd::store4(spill + (k * 3 + r) * 4, l.m[k][r]);
            asm("" : "+m"(spill));  // read the entries back from memory, not from the registers
        }
    }
    // parent * local i.
    template <int i>
    SINEW_SIMD_INLINE Affine4 times(const Affine4& parent) const {
        if constexpr (Wide) {
            return simd::multiply_broadcast<12, 4>(parent, spill + i);
        } else {
            Affine4 r;
#pragma GCC unroll 4
            for (int k = 0; k < 4; ++k)
                r.c[k] = parent.c[0] * lane<i>(local.m[k][0]) + parent.c[1] * lane<i>(local.m[k][1]) +
                         parent.c[2] * lane<i>(local.m[k][2]);
            r.c[3] += parent.c[3];
            return r;
        }
    }
};

// One joint alone: composed in lane 0 as the 4-joint path composes it, for the same bits.
template <bool Wide>
SINEW_SIMD_INLINE Affine4 times_local(const Affine4& parent, const Transform& t) {
    return Block<Wide>(compose4(t, t, t, t)).template times<0>(parent);
}

struct Outputs {
    glm::mat4* models;
    const glm::mat4* inverse_bind;  // null: no fused palette
    glm::mat4* palette;             // each may be null
    AffineRows* rows;
};

template <bool Wide>
SINEW_SIMD_INLINE void write(const Outputs& o, std::size_t j, const Affine4& m) {
    simd::store(o.models[j], m);
    if (!o.inverse_bind) return;
    const Affine4 p = simd::multiply_by<Wide>(m, o.inverse_bind[j]);
    if (o.palette) simd::store(o.palette[j], p);
    if (o.rows) simd::store_rows(&o.rows[j].rows[0].x, p);
}

}  // namespace

bool LocalToModelJob::validate() const {
    if (!skeleton) return false;
    std::size_t n = skeleton->size();
    if (from != Skeleton::no_parent && (from < 0 || std::size_t(from) >= n || to < from)) return false;
    if (inverse_bind.empty()) {
        if (!palette.empty() || !rows.empty()) return false;  // a palette needs its inverse binds
    } else {
        if (inverse_bind.size() < n || (palette.empty() && rows.empty())) return false;
        if (!palette.empty() && palette.size() < n) return false;
        if (!rows.empty() && rows.size() < n) return false;
    }
    return locals.size() >= n && models.size() >= n;
}

namespace {

template <bool Wide>
SINEW_SIMD_INLINE void run_job(const LocalToModelJob& job) {
    const std::int32_t* parents = job.skeleton->parents().data();
    const std::size_t n = job.skeleton->size();
    const Transform* local = job.locals.data();
    const Outputs out{job.models.data(), job.inverse_bind.empty() ? nullptr : job.inverse_bind.data(),
                      job.palette.empty() ? nullptr : job.palette.data(), job.rows.empty() ? nullptr : job.rows.data()};
    const Affine4 root4 = simd::load(job.root);
    if (job.from == Skeleton::no_parent) {
        // The previous joint's matrix stays in registers: in a chain it is the next one's parent.
        Affine4 previous = root4;
        std::size_t j = 0;
        auto parent_of = [&](std::size_t joint) -> Affine4 {
            const std::int32_t p = parents[joint];
            if (p < 0) return root4;
            if (std::size_t(p) + 1 == joint) return previous;
            return simd::load(out.models[std::size_t(p)]);
        };
        for (; j + 4 <= n; j += 4) {
            const Block<Wide> block(compose4(local[j], local[j + 1], local[j + 2], local[j + 3]));
            previous = block.template times<0>(parent_of(j));
            write<Wide>(out, j, previous);
            previous = block.template times<1>(parent_of(j + 1));
            write<Wide>(out, j + 1, previous);
            previous = block.template times<2>(parent_of(j + 2));
            write<Wide>(out, j + 2, previous);
            previous = block.template times<3>(parent_of(j + 3));
            write<Wide>(out, j + 3, previous);
        }
        for (; j < n; ++j) {
            previous = times_local<Wide>(parent_of(j), local[j]);
            write<Wide>(out, j, previous);
        }
        return;
    }
    const std::int32_t from = job.from;
    const auto first = std::size_t(from);
    const std::size_t last = std::min(n - 1, std::size_t(job.to));
    {
        const std::int32_t p = parents[first];
        write<Wide>(out, first, times_local<Wide>(p < 0 ? root4 : simd::load(out.models[std::size_t(p)]), local[first]));
    }
    for (std::size_t j = first + 1; j <= last; ++j) {
        // Parents come before children, so an ancestor chain falls below `from` unless it meets it.
        std::int32_t a = parents[j];
        while (a > from) a = parents[std::size_t(a)];
        if (a != from) continue;
        write<Wide>(out, j, times_local<Wide>(simd::load(out.models[std::size_t(parents[j])]), local[j]));
    }
}

#if SINEW_HAVE_AVX2
SINEW_AVX2 void run_job_avx2(const LocalToModelJob& job) { run_job<true>(job); }
#endif

}  // namespace

bool LocalToModelJob::run() const {
    if (!validate()) return false;
    SINEW_AVX2_OR(run_job_avx2(*this), run_job<false>(*this));
    return true;
}

}  // namespace sinew::animation
