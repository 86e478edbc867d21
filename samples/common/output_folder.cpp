#include "output_folder.hpp"

#include <sinew/animation/error.hpp>
#include <sinew/engine/image.hpp>

#include <fstream>

namespace sinew::samples {

namespace fs = std::filesystem;

OutputFolder::OutputFolder(fs::path folder, std::string flag) : folder_(std::move(folder)), flag_(std::move(flag)) {
    if (folder_.empty()) throw Error(flag_ + ": needs a folder");
    std::error_code ec;
    const bool existed = fs::exists(folder_, ec);
    if (existed && !fs::is_directory(folder_, ec)) throw Error(flag_ + ": " + folder_.string() + " is not a folder");
    if (!existed) {
        // The outermost folder that is not there yet is the one to remove again (a/b/c made
        // from a leaves a as it was).
        made_ = fs::absolute(folder_, ec);
        while (made_.has_parent_path() && made_.parent_path() != made_ && !fs::exists(made_.parent_path(), ec))
            made_ = made_.parent_path();
        fs::create_directories(folder_, ec);
        if (ec) {
            made_.clear();
            throw Error(flag_ + ": cannot create " + folder_.string() + " (" + ec.message() + ")");
        }
    }
    // A folder that exists may still refuse files (permissions, a read-only mount).
    const fs::path probe = folder_ / ".sinew-write-probe";
    std::ofstream(probe) << "probe";
    const bool writable = fs::exists(probe, ec);
    fs::remove(probe, ec);
    if (!writable) {
        if (!made_.empty()) fs::remove_all(made_, ec);
        throw Error(flag_ + ": cannot write into " + folder_.string());
    }
}

OutputFolder::~OutputFolder() {
    if (committed_) return;
    std::error_code ec;
    for (const auto& p : written_) fs::remove(p, ec);
    if (!made_.empty()) fs::remove_all(made_, ec);
}

void OutputFolder::write_text(const std::string& name, const std::string& content) {
    const fs::path file = folder_ / name;
    std::ofstream out(file, std::ios::binary);
    if (!out) throw Error(flag_ + ": cannot write " + file.string());
    written_.push_back(file);  // opened, so ours to remove if the write fails
    out << content;
    out.close();
    if (!out) throw Error(flag_ + ": cannot write " + file.string());
}

void OutputFolder::write_image(const std::string& name, const raster::Image& image) {
    // save_image writes beside the file and renames, so a failure leaves nothing there.
    try {
        engine::save_image(image, folder_ / name);
    } catch (const Error& e) {
        throw Error(flag_ + ": " + e.what());
    }
    written_.push_back(folder_ / name);
}

}  // namespace sinew::samples
