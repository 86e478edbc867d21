#pragma once
// A folder a command writes a report into (`cascades --report`, `validate --report`), all or
// nothing: opening it creates the folder and proves it takes a file before any work is done;
// what is written is removed again (and the folder, when it was made here) unless commit() is
// reached, so a failure leaves nothing half-written. Errors are sinew::Error naming the flag.
#include <sinew/raster/image.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace sinew::viewer {

class ReportFolder {
public:
    ReportFolder(std::filesystem::path folder, std::string flag);
    ~ReportFolder();
    ReportFolder(const ReportFolder&) = delete;
    ReportFolder& operator=(const ReportFolder&) = delete;

    const std::filesystem::path& path() const { return folder_; }
    void write_text(const std::string& name, const std::string& content);
    void write_image(const std::string& name, const raster::Image& image);
    void commit() { committed_ = true; }

private:
    std::filesystem::path folder_;
    std::string flag_;
    bool made_ = false, committed_ = false;
    std::vector<std::filesystem::path> written_;
};

}  // namespace sinew::viewer
