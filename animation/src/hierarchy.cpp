#include <sinew/animation/hierarchy.hpp>

#include "affine.hpp"
#include "simd4.hpp"

#include <algorithm>
#include <cstddef>

namespace sinew::animation {

namespace {

using simd::Affine4;
using simd::f4;

static_assert(sizeof(Transform) == 40 && offsetof(Transform, rotation) == 12 && offsetof(Transform, scale) == 28,
              "compose4 reads a Transform as 10 floats: t.xyz, q.xyzw, s.xyz");

// T * R * S of 4 joints at once, kept in lanes: the transforms are transposed into x, y, z, w
// lanes and the 9 rotation-scale entries computed for the 4 joints together (the same
// arithmetic as detail::compose, so the same bits). m[c][r] is column c, row r of the 4
// matrices (lane i: joint i); column 3 is the translation.
struct Local4 {
    f4 m[4][3];
};

SINEW_SIMD_INLINE Local4 compose4(const Transform* t) {
    const float* f0 = &t[0].translation.x;
    const float* f1 = &t[1].translation.x;
    const float* f2 = &t[2].translation.x;
    const float* f3 = &t[3].translation.x;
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

// parent * (joint i of the 4): simd::multiply with the local's entries broadcast from their
// lanes, so the 4 locals are never transposed back into columns.
template <int i>
SINEW_SIMD_INLINE Affine4 multiply_lane(const Affine4& a, const Local4& b) {
    Affine4 r;
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k)
        r.c[k] = a.c[0] * lane<i>(b.m[k][0]) + a.c[1] * lane<i>(b.m[k][1]) + a.c[2] * lane<i>(b.m[k][2]);
    r.c[3] += a.c[3];
    return r;
}

struct Outputs {
    glm::mat4* models;
    const glm::mat4* inverse_bind;  // null: no fused palette
    glm::mat4* palette;             // each may be null
    AffineRows* rows;
};

SINEW_SIMD_INLINE void write(const Outputs& o, std::size_t j, const Affine4& m) {
    simd::store(o.models[j], m);
    if (!o.inverse_bind) return;
    const Affine4 p = simd::multiply(m, simd::load(o.inverse_bind[j]));
    if (o.palette) simd::store(o.palette[j], p);
    if (o.rows) simd::store_rows(&o.rows[j].rows[0].x, p);
}

SINEW_SIMD_INLINE Affine4 compose1(const Transform& t) { return simd::load(detail::compose(t)); }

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
            const Local4 block = compose4(local + j);
            previous = multiply_lane<0>(parent_of(j), block);
            write(out, j, previous);
            previous = multiply_lane<1>(parent_of(j + 1), block);
            write(out, j + 1, previous);
            previous = multiply_lane<2>(parent_of(j + 2), block);
            write(out, j + 2, previous);
            previous = multiply_lane<3>(parent_of(j + 3), block);
            write(out, j + 3, previous);
        }
        for (; j < n; ++j) {
            previous = simd::multiply(parent_of(j), compose1(local[j]));
            write(out, j, previous);
        }
        return;
    }
    const std::int32_t from = job.from;
    const auto first = std::size_t(from);
    const std::size_t last = std::min(n - 1, std::size_t(job.to));
    {
        const std::int32_t p = parents[first];
        write(out, first, simd::multiply(p < 0 ? root4 : simd::load(out.models[std::size_t(p)]), compose1(local[first])));
    }
    for (std::size_t j = first + 1; j <= last; ++j) {
        // Parents come before children, so an ancestor chain falls below `from` unless it meets it.
        std::int32_t a = parents[j];
        while (a > from) a = parents[std::size_t(a)];
        if (a != from) continue;
        write(out, j, simd::multiply(simd::load(out.models[std::size_t(parents[j])]), compose1(local[j])));
    }
}

}  // namespace

bool LocalToModelJob::run() const {
    if (!validate()) return false;
    run_job(*this);
    return true;
}

}  // namespace sinew::animation
