#include "report_folder.hpp"

#include <sinew/animation/error.hpp>
#include <sinew/engine/image.hpp>

#include <fstream>

namespace sinew::viewer {

namespace fs = std::filesystem;

ReportFolder::ReportFolder(fs::path folder, std::string flag) : folder_(std::move(folder)), flag_(std::move(flag)) {
    if (folder_.empty()) throw Error(flag_ + ": needs a folder");
    std::error_code ec;
    const bool existed = fs::exists(folder_, ec);
    if (existed && !fs::is_directory(folder_, ec)) throw Error(flag_ + ": " + folder_.string() + " is not a folder");
    if (!existed) {
        fs::create_directories(folder_, ec);
        if (ec) throw Error(flag_ + ": cannot create " + folder_.string() + " (" + ec.message() + ")");
        made_ = true;
    }
    // A folder that exists may still refuse files (permissions, a read-only mount).
    const fs::path probe = folder_ / ".sinew-write-probe";
    std::ofstream(probe) << "probe";
    const bool writable = fs::exists(probe, ec);
    fs::remove(probe, ec);
    if (!writable) {
        if (made_) fs::remove(folder_, ec);
        throw Error(flag_ + ": cannot write into " + folder_.string());
    }
}

ReportFolder::~ReportFolder() {
    if (committed_) return;
    std::error_code ec;
    for (const auto& p : written_) fs::remove(p, ec);
    if (made_) fs::remove_all(folder_, ec);
}

void ReportFolder::write_text(const std::string& name, const std::string& content) {
    written_.push_back(folder_ / name);
    std::ofstream out(written_.back(), std::ios::binary);
    out << content;
    out.close();
    if (!out) throw Error(flag_ + ": cannot write " + written_.back().string());
}

void ReportFolder::write_image(const std::string& name, const raster::Image& image) {
    written_.push_back(folder_ / name);
    try {
        engine::save_image(image, written_.back());
    } catch (const Error& e) {
        throw Error(flag_ + ": " + e.what());
    }
}

}  // namespace sinew::viewer
