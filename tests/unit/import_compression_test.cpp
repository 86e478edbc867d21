// Runtime clips on real files: every clip of every file of assimp-testmodels that loads (the
// files walk_models.manifest marks "load"), compressed at the default tolerance with and
// without key reduction, stays within its tolerance by the error report, and is smaller than
// the float clip. The number of clips checked is asserted, so the test cannot pass by skipping.
// And a ratio floor on a CMU capture, so a format or builder change that costs size fails.
#include <sinew/animation/compressed_clip.hpp>
#include <sinew/animation/error.hpp>
#include <sinew/import/load.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

#include "../worst.hpp"

using namespace sinew;

TEST(ImportCompression, EveryClipOfEveryFileWithinTolerance) {
    std::ifstream manifest(std::string(SINEW_SOURCE_DIR) + "/tests/unit/walk_models.manifest");
    ASSERT_TRUE(manifest) << "walk_models.manifest";
    int files = 0, clips = 0;
    std::size_t raw = 0, packed = 0;
    float worst = 0.0f;  // largest error as a fraction of the clip's tolerance
    std::string line;
    while (std::getline(manifest, line)) {
        if (line.rfind("load ", 0) != 0) continue;
        const std::string path = std::string(SINEW_ASSIMP_MODELS) + "/" + line.substr(5);
        SCOPED_TRACE(path);
        animation::Model model;
        try {
            model = import::load(path);
        } catch (const Error& e) {
            ADD_FAILURE() << "the manifest says it loads: " << e.what();
            continue;
        }
        ++files;
        for (const animation::Clip& clip : model.clips) {
            for (const bool reduce : {false, true}) {
                animation::CompressionSettings settings;
                settings.reduce_keys = reduce;
                const animation::CompressedClip c = animation::compress_clip(clip, model.skeleton, settings);
                const animation::ClipError e = animation::measure_clip_error(clip, c, model.skeleton);
                EXPECT_LE(e.max, c.tolerance()) << "clip '" << clip.name() << "' reduce " << reduce << ": joint "
                                                << e.worst_joint << " at " << e.worst_time << " s";
                EXPECT_LE(c.bytes(), clip.key_bytes() + clip.header_bytes() + 24 * clip.track_count())
                    << "clip '" << clip.name() << "'";
                worst = sinew::test::worse(worst, e.max / c.tolerance());
                if (reduce) {
                    raw += clip.key_bytes() + clip.header_bytes();
                    packed += c.bytes();
                }
            }
            ++clips;
        }
    }
    std::printf("%d files, %d clips: %zu bytes as float clips, %zu as runtime clips (keys reduced), largest error "
                "%.2f of the tolerance\n",
                files, clips, raw, packed, double(worst));
    // assimp-testmodels 5.2.5 (Debian 12): 317 files load, 99 clips among them.
    EXPECT_EQ(files, 317);
    EXPECT_EQ(clips, 99);
}

// BVH/01_01.bvh (CMU, 120 frames a second, 31 animated joints x 2752 frames) at the default
// tolerance with key reduction, against raw float keys (40 bytes per animated joint per frame,
// as the bench reports): the segmented format reaches 11.9 : 1 (the whole-track format 7.2).
TEST(ImportCompression, CmuCaptureRatio) {
    const animation::Model model = import::load(std::string(SINEW_ASSIMP_MODELS) + "/BVH/01_01.bvh");
    ASSERT_EQ(model.clips.size(), 1u);
    const animation::Clip& clip = model.clips[0];
    std::size_t animated = 0, frames = 0;
    for (std::size_t j = 0; j < clip.joint_count(); ++j) {
        const std::size_t n = std::max({clip.translation(j).size(), clip.rotation(j).size(), clip.scale(j).size()});
        animated += n > 0;
        frames = std::max(frames, n);
    }
    ASSERT_EQ(animated, 31u);
    ASSERT_EQ(frames, 2752u);
    animation::CompressionSettings settings;
    settings.reduce_keys = true;
    const animation::CompressedClip c = animation::compress_clip(clip, model.skeleton, settings);
    const animation::ClipError e = animation::measure_clip_error(clip, c, model.skeleton);
    const double ratio = 40.0 * double(animated) * double(frames) / double(c.bytes());
    std::printf("01_01: %zu bytes, %.2f : 1, max error %.3e of %.3e\n", c.bytes(), ratio, double(e.max), double(c.tolerance()));
    EXPECT_LE(e.max, c.tolerance());
    EXPECT_GE(ratio, 11.5);
}
