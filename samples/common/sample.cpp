#include "sample.hpp"

#include "output_folder.hpp"

#include <sinew/engine/framebuffer.hpp>
#include <sinew/platform/context.hpp>

#include <epoxy/gl.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace sinew::samples {

std::filesystem::path assets_folder() { return SINEW_SAMPLE_ASSETS; }

namespace {

std::string frame_name(std::string_view name, int index) {
    char number[16];
    std::snprintf(number, sizeof number, "_%04d.png", index);
    return std::string(name) + number;
}

// The flags every sample shares; --shaders is the GL runner's own. A sample without a
// window takes --headless and ignores it.
SampleOptions parse_sample_options(cli::Args& args, bool always_headless) {
    SampleOptions options;
    options.headless = args.flag("--headless") || always_headless;
    if (auto v = args.value("--frames")) options.frames = cli::parse_int("--frames", *v, 1, 100000);
    if (auto v = args.value("--size")) options.size = cli::parse_size("--size", *v);
    if (auto v = args.value("--api")) options.api = engine::parse_api(*v);
    if (auto v = args.value("--time")) options.time = cli::parse_double("--time", *v);
    if (auto v = args.value("--fps")) {
        options.fps = cli::parse_double("--fps", *v);
        if (options.fps <= 0) throw Error("--fps: must be positive");
    }
    if (auto v = args.value("--out")) options.out = *v;
    if (options.headless && options.frames == 0) options.frames = 1;
    return options;
}

Frame frame_at(const SampleOptions& options, int k, int width, int height) {
    return Frame{k, options.time + double(k) / options.fps, width, height};
}

// Called once every frame has rendered; `out` takes them all or, on a failure, none.
void write_frames(const std::vector<raster::Image>& images, OutputFolder& out, std::string_view name) {
    for (std::size_t k = 0; k < images.size(); ++k) out.write_image(frame_name(name, int(k)), images[k]);
    out.commit();
}

int report_errors(std::string_view name, const std::function<int()>& body) {
    try {
        return body();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%.*s: %s\n", int(name.size()), name.data(), e.what());
        return 2;
    }
}

int run(int argc, char** argv, std::string_view name, const SampleFactory& factory) {
    cli::Args args(argc, argv);
    const SampleOptions options = parse_sample_options(args, false);
    const auto shader_folder = args.value("--shaders");
    // Made (and proved writable) before any rendering; what goes wrong later takes it away again.
    std::optional<OutputFolder> out;
    if (options.headless) out.emplace(options.out, "--out");

    engine::ContextDesc desc;
    desc.api = options.api;
    desc.width = options.size.width;
    desc.height = options.size.height;
    desc.title = std::string(name);
    auto context = options.headless ? platform::create_headless_context(desc) : platform::create_window_context(desc);
    const engine::ShaderLibrary shaders(shader_folder ? std::filesystem::path(*shader_folder) : std::filesystem::path());

    SampleContext sample_context{*context, shaders, options, args};
    auto sample = factory(sample_context);
    args.finish();

    if (options.headless) {
        engine::RenderTarget target(options.size.width, options.size.height);
        std::vector<raster::Image> images;
        for (int k = 0; k < options.frames; ++k) {
            target.bind();
            sample->draw(frame_at(options, k, target.width(), target.height()));
            images.push_back(target.read());
            context->check_errors(std::string(name) + " frame " + std::to_string(k));
        }
        if (context->error_count() > 0) {
            std::fprintf(stderr, "%.*s: %d GL errors while rendering\n", int(name.size()), name.data(),
                         context->error_count());
            return 1;
        }
        write_frames(images, *out, name);
        return 0;
    }

    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; !context->should_close() && (options.frames == 0 || k < options.frames); ++k) {
        int w = 0, h = 0;
        context->framebuffer_size(w, h);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, w, h);
        Frame frame = frame_at(options, k, w, h);
        if (options.frames == 0)
            frame.time = options.time + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        sample->draw(frame);
        context->swap_buffers();
        context->poll_events();
        context->check_errors(std::string(name) + " frame " + std::to_string(k));
    }
    return context->error_count() > 0 ? 1 : 0;
}

}  // namespace

// True (and the usage printed) when the arguments ask for help.
bool printed_help(int argc, char** argv, std::string_view name, std::string_view common, std::string_view own) {
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a != "--help" && a != "-h") continue;
        std::printf("usage: %.*s %.*s%s%.*s\n", int(name.size()), name.data(), int(common.size()), common.data(),
                    own.empty() ? "" : " ", int(own.size()), own.data());
        return true;
    }
    return false;
}

constexpr std::string_view gl_sample_flags =
    "[--headless] [--frames N] [--size WxH] [--api gl33|gles30] [--time T] [--fps F] [--out DIR] [--shaders DIR]";

int run_sample(int argc, char** argv, std::string_view name, const SampleFactory& factory, std::string_view own_usage) {
    if (printed_help(argc, argv, name, gl_sample_flags, own_usage)) return 0;
    return report_errors(name, [&] { return run(argc, argv, name, factory); });
}

int run_software_sample(int argc, char** argv, std::string_view name, const SoftwareSampleFactory& factory,
                        std::string_view own_usage) {
    // Always headless: --headless is accepted and changes nothing.
    if (printed_help(argc, argv, name, "[--frames N] [--size WxH] [--time T] [--fps F] [--out DIR]", own_usage)) return 0;
    return report_errors(name, [&] {
        cli::Args args(argc, argv);
        const SampleOptions options = parse_sample_options(args, true);
        // Taken here so that its value is not read as the sample's positional argument.
        if (args.value("--shaders")) throw Error("--shaders: this sample draws without GL shaders");
        OutputFolder out(options.out, "--out");
        auto sample = factory(options, args);
        args.finish();
        std::vector<raster::Image> images;
        for (int k = 0; k < options.frames; ++k)
            images.push_back(sample->render(frame_at(options, k, options.size.width, options.size.height)));
        write_frames(images, out, name);
        return 0;
    });
}

}  // namespace sinew::samples
