// fuzz_isolated DIR [--runs N] [--max-seconds S] [--seed S] [--file-seconds S] [--keep DIR]
//
// Mutation fuzzing of the importer through import::load_isolated: every file under DIR (under
// 256 KiB, any format Assimp reads, the invalid/ folder included) is a seed; each input is a
// seed with 1 to 8 mutations (bit flips, bytes set to edge values, ranges deleted, duplicated
// or spliced in from another seed, truncation), written with the seed's extension so Assimp
// picks its reader by name. Assimp's own crashes and hangs are expected (its 5.2.5 MDL reader
// dies within a few hundred inputs); they must come back as one sinew::Error line. The test
// fails when the parent process gets anything else: another exception type, an error text that
// is not one line starting "import: PATH: ", or a crash of its own (CTest sees that).
// Deterministic for a seed; the counts go to stdout, crash and hang inputs to --keep.
#include <sinew/animation/error.hpp>
#include <sinew/import/load.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Seed {
    std::string extension;
    std::vector<std::uint8_t> bytes;
};

std::vector<std::uint8_t> mutate(const std::vector<Seed>& seeds, std::size_t which, std::mt19937_64& rng) {
    std::vector<std::uint8_t> data = seeds[which].bytes;
    auto pick = [&](std::size_t n) { return n ? std::size_t(rng() % n) : 0; };
    const int count = 1 + int(rng() % 8);
    for (int m = 0; m < count; ++m) {
        const std::size_t n = data.size();
        switch (rng() % 7) {
        case 0:  // flip a bit
            if (n) data[pick(n)] ^= std::uint8_t(1u << (rng() % 8));
            break;
        case 1: {  // an edge value, often a count or a length
            static const std::uint8_t edges[] = {0x00, 0x01, 0x7f, 0x80, 0xfe, 0xff, '0', '9', '-', '"', '<', '{'};
            if (n) data[pick(n)] = edges[rng() % sizeof edges];
            break;
        }
        case 2: {  // 4 bytes of 0xff or 0: a huge or zero 32-bit field
            if (n >= 4) {
                const std::size_t at = pick(n - 3);
                const std::uint8_t v = rng() % 2 ? 0xff : 0x00;
                std::fill(data.begin() + std::ptrdiff_t(at), data.begin() + std::ptrdiff_t(at + 4), v);
            }
            break;
        }
        case 3: {  // delete a range
            if (n) {
                const std::size_t at = pick(n), len = 1 + pick(std::min<std::size_t>(n - at, 256));
                data.erase(data.begin() + std::ptrdiff_t(at), data.begin() + std::ptrdiff_t(at + len));
            }
            break;
        }
        case 4: {  // duplicate a range
            if (n && n < (1u << 20)) {
                const std::size_t at = pick(n), len = 1 + pick(std::min<std::size_t>(n - at, 256));
                std::vector<std::uint8_t> copy(data.begin() + std::ptrdiff_t(at), data.begin() + std::ptrdiff_t(at + len));
                data.insert(data.begin() + std::ptrdiff_t(pick(n)), copy.begin(), copy.end());
            }
            break;
        }
        case 5: {  // splice in a range of another seed
            const Seed& other = seeds[pick(seeds.size())];
            if (!other.bytes.empty() && data.size() < (1u << 20)) {
                const std::size_t at = pick(other.bytes.size());
                const std::size_t len = 1 + pick(std::min<std::size_t>(other.bytes.size() - at, 512));
                data.insert(data.begin() + std::ptrdiff_t(pick(n + 1)), other.bytes.begin() + std::ptrdiff_t(at),
                            other.bytes.begin() + std::ptrdiff_t(at + len));
            }
            break;
        }
        default:  // truncate
            if (n) data.resize(pick(n));
            break;
        }
    }
    return data;
}

std::string kind_of(const std::string& message, const std::string& prefix) {
    const std::string rest = message.substr(prefix.size());
    if (rest.rfind("the importer crashed (", 0) == 0) return rest.substr(13);  // "crashed (signal N)" and the like
    if (rest.rfind("the importer ran past", 0) == 0) return "ran past the limit";
    if (rest.rfind("the importer ran out of memory", 0) == 0) return "ran out of memory";
    if (rest.rfind("the importer", 0) == 0) return "other importer failure: " + rest;
    return "refused";
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: fuzz_isolated DIR [--runs N] [--max-seconds S] [--seed S] [--file-seconds S] [--keep DIR]\n");
        return 2;
    }
    const std::string root = argv[1];
    long runs = 1000;
    double max_seconds = 300, file_seconds = 5;
    unsigned long long seed = 1;
    std::string keep;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (i + 1 >= argc) {
            std::fprintf(stderr, "fuzz_isolated: %s needs a value\n", a.c_str());
            return 2;
        }
        const char* v = argv[++i];
        if (a == "--runs") runs = std::atol(v);
        else if (a == "--max-seconds") max_seconds = std::atof(v);
        else if (a == "--seed") seed = std::strtoull(v, nullptr, 10);
        else if (a == "--file-seconds") file_seconds = std::atof(v);
        else if (a == "--keep") keep = v;
        else {
            std::fprintf(stderr, "fuzz_isolated: unknown argument '%s'\n", a.c_str());
            return 2;
        }
    }

    std::vector<Seed> seeds;
    std::vector<fs::path> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::end(it); it.increment(ec))
        if (it->is_regular_file(ec) && it->file_size(ec) < 256 * 1024 && it->path().has_extension())
            files.push_back(it->path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
        std::ifstream in(f, std::ios::binary);
        seeds.push_back({f.extension().string(),
                         std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>())});
    }
    if (seeds.empty()) {
        std::fprintf(stderr, "fuzz_isolated: no seed files under %s\n", root.c_str());
        return 2;
    }
    const fs::path work = fs::temp_directory_path() / ("sinew-fuzz-isolated-" + std::to_string(getpid()));
    fs::create_directories(work);
    if (!keep.empty()) fs::create_directories(keep);

    std::mt19937_64 rng(seed);
    std::map<std::string, long> counts;
    long done = 0, failures = 0;
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    sinew::import::Options options;
    options.max_palette_joints = 32;
    sinew::import::Isolation isolation;
    isolation.seconds = file_seconds;
    isolation.memory_mib = 1024;
    for (; done < runs && elapsed() < max_seconds; ++done) {
        const std::size_t which = std::size_t(rng() % seeds.size());
        const std::vector<std::uint8_t> input = mutate(seeds, which, rng);
        const std::string path = (work / ("input" + seeds[which].extension)).string();
        std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(input.data()), std::streamsize(input.size()));
        std::string kind;
        try {
            (void)sinew::import::load_isolated(path, options, isolation);
            kind = "loaded";
        } catch (const sinew::Error& e) {
            const std::string message = e.what(), prefix = "import: " + path + ": ";
            if (message.rfind(prefix, 0) != 0 || message.find('\n') != std::string::npos) {
                std::printf("FAIL input %ld (%s): the error is not one 'import: PATH: ' line: %s\n", done,
                            files[which].c_str(), message.c_str());
                ++failures;
                kind = "bad error text";
            } else {
                kind = kind_of(message, prefix);
            }
        } catch (const std::exception& e) {
            std::printf("FAIL input %ld (%s): %s\n", done, files[which].c_str(), e.what());
            ++failures;
            kind = "other exception";
        }
        if (!keep.empty() && kind != "loaded" && kind != "refused" && counts[kind] < 5)
            fs::copy_file(path, fs::path(keep) / ("input-" + std::to_string(done) + "-" + files[which].filename().string()),
                          fs::copy_options::overwrite_existing, ec);
        ++counts[kind];
    }
    fs::remove_all(work, ec);
    std::printf("fuzz_isolated: %ld inputs from %zu seeds in %.0f s (seed %llu):", done, seeds.size(), elapsed(), seed);
    for (const auto& [kind, n] : counts) std::printf(" %s %ld,", kind.c_str(), n);
    std::printf(" parent failures %ld\n", failures);
    return failures ? 1 : 0;
}
