#pragma once
// What every course sample shares: the command line, the context (window or headless EGL),
// the fixed time step, and writing frames. A sample only builds its scene and draws a frame.
//
//   NAME [--headless] [--frames N] [--size WxH] [--api gl33|gles30] [--time T] [--fps F]
//        [--out DIR] [--shaders DIR] plus the sample's own flags
//
// Headless, frame k is drawn at time T + k/F into an offscreen target and written to
// DIR/NAME_kkkk.png once every frame has rendered (a failure leaves no files behind).
// Windowed, the loop runs until the window closes, or for N frames when --frames is given.
// Bad input prints one line "NAME: what is wrong" and exits 2; GL errors exit 1.
// run_software_sample is the same without GL (the software rasterizer): always headless,
// --headless and --api accepted and ignored, --shaders refused.
#include "cli.hpp"

#include <sinew/engine/context.hpp>
#include <sinew/engine/image.hpp>
#include <sinew/engine/shader.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <string_view>

namespace sinew::samples {

struct SampleOptions {
    bool headless = false;
    int frames = 0;  // 0 in a window: until closed; headless default 1
    cli::Size size{640, 480};
    engine::Api api = engine::Api::gl33;
    double time = 0.0;
    double fps = 30.0;
    std::filesystem::path out = "out";
};

struct Frame {
    int index;
    double time;  // seconds
    int width;
    int height;
};

class Sample {
public:
    virtual ~Sample() = default;
    virtual void draw(const Frame& frame) = 0;
};

struct SampleContext {
    engine::Context& context;
    const engine::ShaderLibrary& shaders;
    const SampleOptions& options;
    cli::Args& args;  // the sample's own flags; take them in the factory
};

using SampleFactory = std::function<std::unique_ptr<Sample>(SampleContext&)>;

// `--help` (or -h) anywhere prints "usage: NAME <common flags> <own_usage>" and returns 0
// before anything is opened.
int run_sample(int argc, char** argv, std::string_view name, const SampleFactory& factory,
               std::string_view own_usage = {});

class SoftwareSample {
public:
    virtual ~SoftwareSample() = default;
    virtual raster::Image render(const Frame& frame) = 0;
};

// Takes the sample's own flags from args.
using SoftwareSampleFactory = std::function<std::unique_ptr<SoftwareSample>(const SampleOptions&, cli::Args&)>;

int run_software_sample(int argc, char** argv, std::string_view name, const SoftwareSampleFactory& factory,
                        std::string_view own_usage = {});

// The folder of the images the samples ship (samples/assets), for their default textures.
std::filesystem::path assets_folder();

}  // namespace sinew::samples
