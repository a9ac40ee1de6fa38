// Thin RAII layer over the HDF5 C API: files (serial or parallel MPI-IO), whole
// datasets of double / int32 / int64 / uint8, attributes, and collective writes of
// rows at given global positions (cell fields in global numbering).
#pragma once

#include "io/collective_write.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace spinflex {

class Hdf5Handle {
  public:
    Hdf5Handle() = default;
    Hdf5Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    Hdf5Handle(Hdf5Handle&& other) noexcept { *this = std::move(other); }
    Hdf5Handle& operator=(Hdf5Handle&& other) noexcept;
    Hdf5Handle(const Hdf5Handle&) = delete;
    Hdf5Handle& operator=(const Hdf5Handle&) = delete;
    ~Hdf5Handle() { reset(); }
    void reset();
    hid_t get() const { return id_; }
    hid_t release() {
        const hid_t id = id_;
        id_ = -1;
        return id;
    }

  private:
    hid_t id_ = -1;
    herr_t (*close_)(hid_t) = nullptr;
};

enum class Hdf5Mode { create, read, read_write };

class Hdf5File {
  public:
    // parallel = true: collective open on every rank through MPI-IO.
    Hdf5File(const std::string& path, Hdf5Mode mode, bool parallel = false);
    hid_t id() const { return file_.get(); }
    const std::string& path() const { return path_; }
    void flush() const;
    void close() { file_.reset(); }
    // Closes, throwing when what was still buffered cannot be written (collective on a
    // parallel file).
    void close_checked();

    bool exists(const std::string& name) const;
    // Names of the members of a group (datasets and groups), in name order.
    std::vector<std::string> members(const std::string& group) const;
    void create_group(const std::string& name) const; // also creates missing parents

    // Whole dataset from one process (serial files), shape rows x columns.
    template <class T>
    void write(const std::string& name, std::span<const T> data, std::size_t columns = 1) const;
    template <class T> std::vector<T> read(const std::string& name) const;
    std::vector<std::size_t> shape(const std::string& name) const;

    // Collective (parallel file): dataset of global_rows x columns; this rank writes the
    // rows listed in `rows` (global positions) with `data` (rows.size() x columns). In
    // passes of at most values_per_pass() values per rank, which bounds the write's
    // buffers (five copies of a pass's values: what the all-to-all that sends each row to
    // its writer needs).
    template <class T>
    void write_rows(const std::string& name, std::size_t global_rows, std::size_t columns,
                    std::span<const std::int64_t> rows, std::span<const T> data) const;
    // Independent read of selected rows (any file).
    template <class T>
    std::vector<T> read_rows(const std::string& name, std::span<const std::int64_t> rows) const;

    void write_attribute(const std::string& object, const std::string& name, double value) const;
    void write_attribute(const std::string& object, const std::string& name, long long value) const;
    void write_attribute(const std::string& object, const std::string& name,
                         const std::string& value) const;
    void write_attribute(const std::string& object, const std::string& name,
                         const std::vector<double>& values) const;
    bool has_attribute(const std::string& object, const std::string& name) const;
    double read_double_attribute(const std::string& object, const std::string& name) const;
    std::vector<double> read_double_attributes(const std::string& object,
                                               const std::string& name) const;
    long long read_integer_attribute(const std::string& object, const std::string& name) const;
    std::string read_string_attribute(const std::string& object, const std::string& name) const;

    void write_strings(const std::string& name, const std::vector<std::string>& values) const;
    std::vector<std::string> read_strings(const std::string& name) const;

    // Collective (parallel file): a 1-column dataset of global_rows; this rank writes runs
    // of consecutive rows, run i from row starts[i] with values[offsets[i] .. offsets[i +
    // 1]) (a mixed topology's records, without a row number per value).
    template <class T>
    void write_row_runs(const std::string& name, std::size_t global_rows,
                        std::span<const std::int64_t> starts, std::span<const std::int64_t> offsets,
                        std::span<const T> values) const;
    std::size_t values_per_pass() const { return values_per_pass_; }
    void set_values_per_pass(std::size_t values) {
        values_per_pass_ = std::max<std::size_t>(1, values);
    }

    // A collective write's guard (collective_write.hpp): every writing call below runs as
    // one of its steps, so a failure on one rank stops all ranks at the same call.
    void set_guard(CollectiveWrite* guard) { guard_ = guard; }

  private:
    // visit(f) calls f(row, values) for each row this rank writes (`columns` values each).
    template <class T, class Rows>
    void write_rows_in_blocks(const std::string& name, hid_t set, hid_t space,
                              std::size_t global_rows, std::size_t columns,
                              const Rows& visit) const;
    hid_t create_dataset(const std::string& name, hid_t type, hid_t space) const;
    template <class F> void guarded(F&& write) const {
        if (guard_)
            guard_->step(write);
        else
            write();
    }
    [[noreturn]] void fail(const std::string& what) const;
    std::string path_;
    bool parallel_ = false;
    Hdf5Handle file_;
    CollectiveWrite* guard_ = nullptr;
    // 2^18 values (2 MB of doubles) per rank and pass: the 1.1 M-cell missile's solution
    // fields in 11 passes on 2 ranks, a few MPI calls more against 140 MB less at the peak
    // (peak 1311 -> 1147-1169 MB per rank; 2^20: 1174-1184 MB; scripts/bench-setup.sh).
    std::size_t values_per_pass_ = std::size_t(1) << 18;
};

} // namespace spinflex
