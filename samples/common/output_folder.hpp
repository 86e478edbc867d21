#pragma once
// A folder a program writes its results into (a sample's, `sinew render`'s and `bake`'s
// `--out`, `cascades --report`, `validate --report`), all or nothing: opening it creates the
// folder and proves it takes a file before any work is done; what is written is removed again
// (and the folders, when they were made here) unless commit() is reached, so a failure leaves
// nothing half-written. A file is counted as written only once it is complete, so what stood
// there before (a folder of that name) is never removed. Errors are sinew::Error naming the
// flag.
#include <sinew/raster/image.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace sinew::samples {

class OutputFolder {
public:
    OutputFolder(std::filesystem::path folder, std::string flag);
    ~OutputFolder();
    OutputFolder(const OutputFolder&) = delete;
    OutputFolder& operator=(const OutputFolder&) = delete;

    const std::filesystem::path& path() const { return folder_; }
    void write_text(const std::string& name, const std::string& content);
    void write_image(const std::string& name, const raster::Image& image);
    void commit() { committed_ = true; }

private:
    std::filesystem::path folder_;
    std::string flag_;
    std::filesystem::path made_;  // the outermost folder made here, or empty
    bool committed_ = false;
    std::vector<std::filesystem::path> written_;
};

}  // namespace sinew::samples
