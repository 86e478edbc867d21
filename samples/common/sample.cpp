#include "sample.hpp"

#include <sinew/engine/framebuffer.hpp>
#include <sinew/engine/image.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace sinew::samples {

std::filesystem::path assets_folder() { return SINEW_SAMPLE_ASSETS; }

namespace {

// Fails early, before any rendering, when frames could not be written there.
void check_writable(const std::filesystem::path& folder) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) throw Error("--out: cannot create " + folder.string() + " (" + ec.message() + ")");
    const auto probe = folder / ".sinew-write-test";
    {
        std::ofstream out(probe);
        if (!out) throw Error("--out: cannot write to " + folder.string());
    }
    std::filesystem::remove(probe, ec);
}

std::string frame_name(std::string_view name, int index) {
    char number[16];
    std::snprintf(number, sizeof number, "_%04d.png", index);
    return std::string(name) + number;
}

int run(int argc, char** argv, std::string_view name, const SampleFactory& factory) {
    cli::Args args(argc, argv);
    SampleOptions options;
    options.headless = args.flag("--headless");
    if (auto v = args.value("--frames")) options.frames = cli::parse_int("--frames", *v, 1, 100000);
    if (auto v = args.value("--size")) options.size = cli::parse_size("--size", *v);
    if (auto v = args.value("--api")) options.api = engine::parse_api(*v);
    if (auto v = args.value("--time")) options.time = cli::parse_double("--time", *v);
    if (auto v = args.value("--fps")) {
        options.fps = cli::parse_double("--fps", *v);
        if (options.fps <= 0) throw Error("--fps: must be positive");
    }
    if (auto v = args.value("--out")) options.out = *v;
    const auto shader_folder = args.value("--shaders");
    if (options.headless && options.frames == 0) options.frames = 1;
    if (options.headless) check_writable(options.out);

    engine::ContextDesc desc;
    desc.api = options.api;
    desc.width = options.size.width;
    desc.height = options.size.height;
    desc.title = std::string(name);
    auto context = options.headless ? engine::create_headless_context(desc) : engine::create_window_context(desc);
    const engine::ShaderLibrary shaders(shader_folder ? std::filesystem::path(*shader_folder) : std::filesystem::path());

    SampleContext sample_context{*context, shaders, options, args};
    auto sample = factory(sample_context);
    args.finish();

    const auto frame_at = [&](int k, int w, int h) {
        return Frame{k, options.time + double(k) / options.fps, w, h};
    };

    if (options.headless) {
        engine::RenderTarget target(options.size.width, options.size.height);
        std::vector<engine::Image> images;
        for (int k = 0; k < options.frames; ++k) {
            target.bind();
            sample->draw(frame_at(k, target.width(), target.height()));
            images.push_back(target.read());
            context->check_errors(std::string(name) + " frame " + std::to_string(k));
        }
        if (context->error_count() > 0) {
            std::fprintf(stderr, "%.*s: %d GL errors while rendering\n", int(name.size()), name.data(),
                         context->error_count());
            return 1;
        }
        std::vector<std::filesystem::path> written;
        try {
            for (int k = 0; k < options.frames; ++k) {
                written.push_back(options.out / frame_name(name, k));
                engine::save_image(images[std::size_t(k)], written.back());
            }
        } catch (...) {
            std::error_code ec;
            for (auto& p : written) std::filesystem::remove(p, ec);
            throw;
        }
        return 0;
    }

    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; !context->should_close() && (options.frames == 0 || k < options.frames); ++k) {
        int w = 0, h = 0;
        context->framebuffer_size(w, h);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, w, h);
        Frame frame = frame_at(k, w, h);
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

int run_sample(int argc, char** argv, std::string_view name, const SampleFactory& factory) {
    try {
        return run(argc, argv, name, factory);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%.*s: %s\n", int(name.size()), name.data(), e.what());
        return 2;
    }
}

}  // namespace sinew::samples
