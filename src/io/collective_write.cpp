#include "io/collective_write.hpp"

#include "core/collective_error.hpp"
#include "io/hdf5_file.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sys/statvfs.h>

namespace spinflex {

CollectiveWrite::CollectiveWrite(const Communicator& communicator, std::string path)
    : communicator_(communicator), path_(std::move(path)) {}

void CollectiveWrite::inject_failure() {
    // Steps are counted over the job since the hook was set (or last changed), so that a
    // test can pick any write.
    static int steps = 0;
    static std::string last;
    const char* hook = std::getenv("SPINFLEX_TEST_FAIL_WRITE");
    if (!hook) return;
    if (last != hook) last = hook, steps = 0;
    steps_ = ++steps;
    int rank = -1, step = -1;
    if (std::sscanf(hook, "%d:%d", &rank, &step) == 2 && rank == communicator_.rank() &&
        step == steps_)
        throw Error(path_ + ": write failed (injected by SPINFLEX_TEST_FAIL_WRITE)");
}

void CollectiveWrite::agree() {
    if (!communicator_.any(!message_.empty())) return;
    failed_ = true;
    // The first failing rank's message, on every rank.
    std::vector<char> mine(message_.begin(), message_.end());
    const auto all = communicator_.all_gather(std::vector<std::int32_t>{std::int32_t(mine.size())});
    int source = 0;
    while (source < int(all.size()) && all[source] == 0)
        ++source;
    std::string message = message_;
    communicator_.broadcast(message, source);
    message_ = message;
}

void CollectiveWrite::finish() const {
    if (!failed_) return;
    std::string reason = message_;
    const std::filesystem::path folder = std::filesystem::absolute(path_).parent_path();
    struct statvfs space {};
    if (statvfs(folder.c_str(), &space) == 0 &&
        double(space.f_bavail) * double(space.f_frsize) < 4.0 * 1024 * 1024)
        reason += " (no space left on device: " + folder.string() + " is full)";
    throw CollectiveError(reason);
}

std::string describe(const FileWriteReport& report) {
    char text[64];
    std::snprintf(text, sizeof text, " (%.1f MB in %.2f s)", report.bytes / 1e6, report.seconds);
    return report.path + text;
}

FileWriteReport write_parallel_file(const Communicator& communicator, const std::string& path,
                                    const std::function<void(Hdf5File&)>& body) {
    const auto start = std::chrono::steady_clock::now();
    const std::string temporary = path + ".tmp";
    CollectiveWrite guard(communicator, path);
    {
        std::optional<Hdf5File> file;
        guard.step([&] { file.emplace(temporary, Hdf5Mode::create, true); });
        if (file) {
            file->set_guard(&guard);
            body(*file);
            file->close_checked();
        }
    }
    std::string failure;
    if (communicator.is_root()) {
        std::error_code error;
        if (guard.failed())
            std::filesystem::remove(temporary, error);
        else if (std::filesystem::rename(temporary, path, error); error)
            failure = path + ": cannot move the written file into place: " + error.message();
    }
    guard.finish();
    communicator.broadcast(failure);
    if (!failure.empty()) throw CollectiveError(failure);
    FileWriteReport report{
        path, 0.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
    std::error_code error;
    if (communicator.is_root()) report.bytes = double(std::filesystem::file_size(path, error));
    return report;
}

} // namespace spinflex
