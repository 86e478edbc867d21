// The handbook's lightmaps: the demo's ground and boxes lit only by light baked beforehand
// (sinew::lightmap: a shadow ray per light for every texel, Lambert's term, 1/r^2 for the point
// light, ambient occlusion), applied in two passes with blending as the handbook does or in one
// pass through a second UV set; the demo character walks through it with real-time cascaded
// shadows, so baked and real-time shadows meet on one ground.
//
//   09_lightmaps [sample flags] [--method one-pass|two-pass|alternate] [--bake] [--no-character]
//                [--cascades M] [--show lit|unlit|baked-shadow|realtime-shadow]
//
// The map is cached as OUT/lightmap.exr (and a lightmap.png to look at) and reused while the
// scene and the bake settings hash the same; --bake rebakes. `alternate` switches between the
// methods every two seconds, to see in a window that they match.
#include "lightmapped_scene.hpp"
#include "sample.hpp"

#include <cmath>
#include <cstdio>

namespace {

using namespace sinew;
using Options = samples::LightmapSceneOptions;

class Lightmaps final : public samples::Sample {
public:
    Lightmaps(samples::SampleContext& s, const Options& options, bool alternate)
        : scene_(s.context, s.shaders, options), alternate_(alternate) {
        const auto& map = scene_.lightmap();
        if (scene_.baked())
            std::printf("09_lightmaps: baked %dx%d lightmap (%llu texels, %.2fM rays, %d threads) in %.2f s into %s\n",
                        map.width(), map.height(), static_cast<unsigned long long>(map.stats.texels),
                        double(map.stats.shadow_rays + map.stats.ao_rays + map.stats.bounce_rays) * 1e-6, map.stats.threads, map.stats.seconds,
                        (options.cache / "lightmap.exr").c_str());
        else
            std::printf("09_lightmaps: reused the cached lightmap %s\n", (options.cache / "lightmap.exr").c_str());
    }

    void draw(const samples::Frame& frame) override {
        if (alternate_)
            scene_.set_method(std::fmod(frame.time, 4.0) < 2.0 ? Options::Method::one_pass : Options::Method::two_pass);
        scene_.draw(float(frame.time), frame.width, frame.height);
    }

private:
    samples::LightmappedScene scene_;
    bool alternate_;
};

}  // namespace

int main(int argc, char** argv) {
    return samples::run_sample(argc, argv, "09_lightmaps", [](samples::SampleContext& s) {
        Options o;
        bool alternate = false;
        const std::string method = s.args.value_or("--method", "one-pass");
        if (method == "one-pass") o.method = Options::Method::one_pass;
        else if (method == "two-pass") o.method = Options::Method::two_pass;
        else if (method == "alternate") alternate = true;
        else throw Error("--method: '" + method + "' is not one-pass, two-pass or alternate");
        const std::string show = s.args.value_or("--show", "lit");
        if (show == "lit") o.show = Options::Show::lit;
        else if (show == "unlit") o.show = Options::Show::unlit;
        else if (show == "baked-shadow") o.show = Options::Show::baked_shadow;
        else if (show == "realtime-shadow") o.show = Options::Show::realtime_shadow;
        else throw Error("--show: '" + show + "' is not lit, unlit, baked-shadow or realtime-shadow");
        o.rebake = s.args.flag("--bake");
        o.character = !s.args.flag("--no-character");
        if (auto v = s.args.value("--cascades")) o.cascades = cli::parse_int("--cascades", *v, 0, shadows::max_cascades);
        o.cache = s.options.out;
        // Every flag is known before the bake, which can take a while.
        s.args.finish();
        return std::make_unique<Lightmaps>(s, o, alternate);
    }, "[--method one-pass|two-pass|alternate] [--bake] [--no-character] [--cascades M] "
       "[--show lit|unlit|baked-shadow|realtime-shadow]");
}
