// The steps of a collective parallel-HDF5 write, so that a failure on one rank (a full
// disk, a quota) ends the write on every rank at the same point: after each step the ranks
// agree whether any failed; from then on no rank enters another collective call, every
// rank closes the file (itself a collective) and throws the same CollectiveError, with
// the first failing rank's message (and "no space left on device" when the folder's file
// system is full). Without it the failing rank unwinds, closing the file, while the others
// wait in the next collective call: the job hangs.
// A test hook: SPINFLEX_TEST_FAIL_WRITE=RANK:STEP makes that rank report its STEP-th step
// (counted from 1 since the variable took this value) as failed, as a full disk would.
#pragma once

#include "parallel/communicator.hpp"

#include <functional>
#include <string>

namespace spinflex {

class CollectiveWrite {
  public:
    CollectiveWrite(const Communicator& communicator, std::string path);
    // Runs `step` unless an earlier one failed on some rank; then the ranks agree.
    template <class Step> void step(Step&& step) {
        if (failed_) return;
        try {
            step();
            inject_failure();
        } catch (const std::exception& error) {
            message_ = error.what();
        }
        agree();
    }
    bool failed() const { return failed_; }
    // Throws the CollectiveError when a step failed (after the caller closed the file).
    void finish() const;

  private:
    void inject_failure();
    void agree();
    const Communicator& communicator_;
    std::string path_, message_;
    bool failed_ = false;
    int steps_ = 0;
};

class Hdf5File;

// What a write took: the file, its size and the wall time from the open to the rename (rank
// 0's clock), for the run's log.
struct FileWriteReport {
    std::string path;
    double bytes = 0.0, seconds = 0.0;
};
// "PATH (108.2 MB in 3.10 s)"
std::string describe(const FileWriteReport& report);

// Writes the parallel HDF5 file `path` through `path.tmp`: `body` writes into it (every
// call guarded); when every rank succeeded rank 0 renames it into place (atomic on POSIX
// file systems), else the temporary is removed and every rank throws the same
// CollectiveError. Either way a previous file under `path` is left intact until the new
// one is complete. Collective.
FileWriteReport write_parallel_file(const Communicator& communicator, const std::string& path,
                                    const std::function<void(Hdf5File&)>& body);

} // namespace spinflex
