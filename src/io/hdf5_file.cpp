#include "io/hdf5_file.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "parallel/communicator.hpp"
#include "parallel/hdf5_access.hpp"

#include <algorithm>

namespace spinflex {
namespace {

template <class T> hid_t native_type();
template <> hid_t native_type<double>() {
    return H5T_NATIVE_DOUBLE;
}
template <> hid_t native_type<std::int32_t>() {
    return H5T_NATIVE_INT32;
}
template <> hid_t native_type<std::int64_t>() {
    return H5T_NATIVE_INT64;
}
template <> hid_t native_type<std::uint8_t>() {
    return H5T_NATIVE_UINT8;
}

Hdf5Handle dataspace(std::size_t rows, std::size_t columns) {
    const hsize_t dims[2] = {rows, columns};
    return {H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), H5Sclose};
}

} // namespace

Hdf5Handle& Hdf5Handle::operator=(Hdf5Handle&& other) noexcept {
    if (this != &other) {
        reset();
        id_ = other.id_;
        close_ = other.close_;
        other.id_ = -1;
    }
    return *this;
}

void Hdf5Handle::reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
}

Hdf5File::Hdf5File(const std::string& path, Hdf5Mode mode, bool parallel)
    : path_(path), parallel_(parallel) {
    H5Eset_auto(H5E_DEFAULT, nullptr, nullptr); // errors are reported by exceptions
    Hdf5Handle access(parallel ? parallel_file_access() : H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    hid_t id = -1;
    if (mode == Hdf5Mode::create)
        id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get());
    else
        id = H5Fopen(path.c_str(), mode == Hdf5Mode::read ? H5F_ACC_RDONLY : H5F_ACC_RDWR,
                     access.get());
    if (id < 0 && mode != Hdf5Mode::create && !std::filesystem::exists(path))
        throw Error(path + ": no such file");
    if (id < 0)
        throw Error(path + ": cannot " + (mode == Hdf5Mode::create ? "create" : "open") +
                    " HDF5 file" +
                    (mode == Hdf5Mode::create ? " (does the directory exist and is it writable?)"
                                              : " (not an HDF5 file, or damaged)"));
    file_ = Hdf5Handle(id, H5Fclose);
}

void Hdf5File::fail(const std::string& what) const {
    throw Error(path_ + ": " + what);
}

void Hdf5File::close_checked() {
    guarded([&] {
        const hid_t id = file_.release();
        if (id >= 0 && H5Fclose(id) < 0) fail("cannot write the rest of the file (closing failed)");
    });
}

void Hdf5File::flush() const {
    guarded([&] { H5Fflush(id(), H5F_SCOPE_GLOBAL); });
}

bool Hdf5File::exists(const std::string& name) const {
    std::size_t position = 0;
    while ((position = name.find('/', position + 1)) != std::string::npos)
        if (H5Lexists(id(), name.substr(0, position).c_str(), H5P_DEFAULT) <= 0) return false;
    return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::string> Hdf5File::members(const std::string& group) const {
    std::vector<std::string> names;
    if (!exists(group) && group != "/") return names;
    auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
    };
    hsize_t index = 0;
    if (H5Literate_by_name(id(), group.c_str(), H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names,
                           H5P_DEFAULT) < 0)
        fail("cannot list group " + group);
    return names;
}

void Hdf5File::create_group(const std::string& name) const {
    guarded([&] {
        Hdf5Handle list(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
        H5Pset_create_intermediate_group(list.get(), 1);
        Hdf5Handle group(H5Gcreate2(id(), name.c_str(), list.get(), H5P_DEFAULT, H5P_DEFAULT),
                         H5Gclose);
        if (group.get() < 0) fail("cannot create group " + name);
    });
}

template <class T>
void Hdf5File::write(const std::string& name, std::span<const T> data, std::size_t columns) const {
    guarded([&] {
        Hdf5Handle list(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
        H5Pset_create_intermediate_group(list.get(), 1);
        const std::size_t rows = columns ? data.size() / columns : 0;
        Hdf5Handle space = dataspace(rows, columns);
        Hdf5Handle set(H5Dcreate2(id(), name.c_str(), native_type<T>(), space.get(), list.get(),
                                  H5P_DEFAULT, H5P_DEFAULT),
                       H5Dclose);
        if (set.get() < 0) fail("cannot create dataset " + name);
        if (!data.empty() &&
            H5Dwrite(set.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
            fail("cannot write dataset " + name);
    });
}

std::vector<std::size_t> Hdf5File::shape(const std::string& name) const {
    Hdf5Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (set.get() < 0) fail("no dataset " + name);
    Hdf5Handle space(H5Dget_space(set.get()), H5Sclose);
    hsize_t dims[8] = {};
    const int rank = H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    return std::vector<std::size_t>(dims, dims + std::max(rank, 0));
}

template <class T> std::vector<T> Hdf5File::read(const std::string& name) const {
    Hdf5Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (set.get() < 0) fail("no dataset " + name);
    Hdf5Handle space(H5Dget_space(set.get()), H5Sclose);
    std::vector<T> data(std::size_t(H5Sget_simple_extent_npoints(space.get())));
    if (!data.empty() &&
        H5Dread(set.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
        fail("cannot read dataset " + name);
    return data;
}

namespace {
// Selects whole rows (each row `columns` long) of a 1-D or 2-D dataspace.
void select_rows(hid_t space, std::span<const std::int64_t> rows, std::size_t columns) {
    if (rows.empty()) {
        H5Sselect_none(space);
        return;
    }
    std::vector<hsize_t> coordinates;
    coordinates.reserve(rows.size() * columns * (columns == 1 ? 1 : 2));
    for (std::int64_t row : rows)
        for (std::size_t k = 0; k < columns; ++k) {
            coordinates.push_back(hsize_t(row));
            if (columns > 1) coordinates.push_back(k);
        }
    H5Sselect_elements(space, H5S_SELECT_SET, rows.size() * columns, coordinates.data());
}
} // namespace

namespace {
// The order that sorts `rows` ascending. HDF5 turns an unsorted point selection in
// MPI-IO into a permutation built with one memmove per point (quadratic: 24 s for the
// 81 478-cell missile state on one rank); sorted, the same write takes milliseconds.
std::vector<std::size_t> ascending_order(std::span<const std::int64_t> rows) {
    std::vector<std::size_t> order(rows.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    if (!std::is_sorted(rows.begin(), rows.end()))
        std::sort(order.begin(), order.end(),
                  [&](std::size_t a, std::size_t b) { return rows[a] < rows[b]; });
    return order;
}

// Rows [first, first + count) x columns of a 1-D or 2-D dataspace (count 0: none).
void select_block(hid_t space, std::size_t first, std::size_t count, std::size_t columns) {
    if (count == 0) {
        H5Sselect_none(space);
        return;
    }
    const hsize_t start[2] = {first, 0}, size[2] = {count, columns};
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, size, nullptr);
}
} // namespace

hid_t Hdf5File::create_dataset(const std::string& name, hid_t type, hid_t space) const {
    Hdf5Handle list(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(list.get(), 1);
    const hid_t set =
        H5Dcreate2(id(), name.c_str(), type, space, list.get(), H5P_DEFAULT, H5P_DEFAULT);
    if (set < 0) fail("cannot create dataset " + name);
    return set;
}

template <class T>
void Hdf5File::write_rows(const std::string& name, std::size_t global_rows, std::size_t columns,
                          std::span<const std::int64_t> rows, std::span<const T> data) const {
    guarded([&] {
        Hdf5Handle space = dataspace(global_rows, columns);
        Hdf5Handle set(create_dataset(name, native_type<T>(), space.get()), H5Dclose);
        if (parallel_) {
            write_rows_in_blocks<T>(name, set.get(), space.get(), global_rows, columns,
                                    [&](auto&& f) {
                                        for (std::size_t i = 0; i < rows.size(); ++i)
                                            f(std::size_t(rows[i]), data.data() + i * columns);
                                    });
            return;
        }
        const std::vector<std::size_t> order = ascending_order(rows);
        std::vector<std::int64_t> sorted_rows(rows.size());
        std::vector<T> sorted_data(rows.size() * columns);
        for (std::size_t i = 0; i < order.size(); ++i) {
            sorted_rows[i] = rows[order[i]];
            for (std::size_t k = 0; k < columns; ++k)
                sorted_data[i * columns + k] = data[order[i] * columns + k];
        }
        select_rows(space.get(), sorted_rows, columns);
        const hsize_t count = rows.size() * columns;
        Hdf5Handle memory(H5Screate_simple(1, &count, nullptr), H5Sclose);
        if (rows.empty()) H5Sselect_none(memory.get());
        Hdf5Handle transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
        if (H5Dwrite(set.get(), native_type<T>(), memory.get(), space.get(), transfer.get(),
                     sorted_data.data()) < 0)
            fail("cannot write dataset " + name);
    });
}

template <class T>
void Hdf5File::write_row_runs(const std::string& name, std::size_t global_rows,
                              std::span<const std::int64_t> starts,
                              std::span<const std::int64_t> offsets,
                              std::span<const T> values) const {
    if (!parallel_) { // a serial file: one row number per value
        std::vector<std::int64_t> rows(values.size());
        for (std::size_t i = 0; i < starts.size(); ++i)
            for (std::int64_t k = offsets[i]; k < offsets[i + 1]; ++k)
                rows[std::size_t(k)] = starts[i] + (k - offsets[i]);
        write_rows<T>(name, global_rows, 1, rows, values);
        return;
    }
    guarded([&] {
        Hdf5Handle space = dataspace(global_rows, 1);
        Hdf5Handle set(create_dataset(name, native_type<T>(), space.get()), H5Dclose);
        write_rows_in_blocks<T>(name, set.get(), space.get(), global_rows, 1, [&](auto&& f) {
            for (std::size_t i = 0; i < starts.size(); ++i)
                for (std::int64_t k = offsets[i]; k < offsets[i + 1]; ++k)
                    f(std::size_t(starts[i] + (k - offsets[i])), values.data() + k);
        });
    });
}

// A parallel file: in each pass (a range of rows, the same on every rank) rank r writes
// the contiguous block of rows [r B, (r + 1) B) of the range, B = ceil(range / P), after an
// all-to-all that sends every row to the rank of its block. One hyperslab per rank instead
// of a point selection of every value: HDF5 turns the points into an MPI type of one entry
// each (the fine missile's 1.1 M-cell checkpoint and solution took 18 s; the disk takes
// 150 MB in under a second). Rows nobody writes are zero. A pass whose write fails on a
// rank still runs the later passes' collectives there; it fails after the last.
template <class T, class Rows>
void Hdf5File::write_rows_in_blocks(const std::string& name, hid_t set, hid_t space,
                                    std::size_t global_rows, std::size_t columns,
                                    const Rows& visit) const {
    const Communicator world = Communicator::world();
    const std::size_t ranks = std::size_t(world.size());
    const std::size_t budget = values_per_pass_ * ranks; // values of all ranks per pass
    const std::size_t passes =
        std::max<std::size_t>(1, (global_rows * columns + budget - 1) / budget);
    const std::size_t pass_rows = (global_rows + passes - 1) / passes;
    bool written = true;
    for (std::size_t pass = 0; pass < passes; ++pass) {
        const std::size_t low = std::min(global_rows, pass * pass_rows);
        const std::size_t high = std::min(global_rows, low + pass_rows);
        const std::size_t block = std::max<std::size_t>(1, (high - low + ranks - 1) / ranks);
        std::vector<std::vector<std::int64_t>> send_rows(ranks);
        std::vector<std::vector<T>> send_data(ranks);
        visit([&](std::size_t row, const T* values) {
            if (row < low || row >= high) return;
            const std::size_t to = std::min((row - low) / block, ranks - 1);
            send_rows[to].push_back(std::int64_t(row));
            send_data[to].insert(send_data[to].end(), values, values + columns);
        });
        const auto received_rows = world.all_to_all(send_rows);
        send_rows.clear();
        const auto received_data = world.all_to_all(send_data);
        send_data.clear();
        const std::size_t first = std::min(high, low + std::size_t(world.rank()) * block);
        const std::size_t count = std::min(high, first + block) - first;
        std::vector<T> buffer(count * columns, T(0));
        for (std::size_t r = 0; r < ranks; ++r)
            for (std::size_t i = 0; i < received_rows[r].size(); ++i)
                std::copy_n(
                    received_data[r].begin() + std::ptrdiff_t(i * columns), columns,
                    buffer.begin() +
                        std::ptrdiff_t((std::size_t(received_rows[r][i]) - first) * columns));
        select_block(space, first, count, columns);
        const hsize_t values = count * columns;
        Hdf5Handle memory(H5Screate_simple(1, &values, nullptr), H5Sclose);
        if (count == 0) H5Sselect_none(memory.get());
        Hdf5Handle transfer(collective_transfer(), H5Pclose);
        if (H5Dwrite(set, native_type<T>(), memory.get(), space, transfer.get(), buffer.data()) < 0)
            written = false;
    }
    if (!written) fail("cannot write dataset " + name);
}

template <class T>
std::vector<T> Hdf5File::read_rows(const std::string& name,
                                   std::span<const std::int64_t> rows) const {
    Hdf5Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (set.get() < 0) fail("no dataset " + name);
    Hdf5Handle space(H5Dget_space(set.get()), H5Sclose);
    hsize_t dims[2] = {0, 1};
    const int rank = H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    const std::size_t columns = rank == 2 ? dims[1] : 1;
    for (std::int64_t row : rows)
        if (row < 0 || hsize_t(row) >= dims[0])
            fail("row " + std::to_string(row) + " out of range in " + name);
    const std::vector<std::size_t> order = ascending_order(rows);
    std::vector<std::int64_t> sorted_rows(rows.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        sorted_rows[i] = rows[order[i]];
    select_rows(space.get(), sorted_rows, columns);
    std::vector<T> sorted_data(rows.size() * columns);
    const hsize_t count = sorted_data.size();
    Hdf5Handle memory(H5Screate_simple(1, &count, nullptr), H5Sclose);
    if (rows.empty()) H5Sselect_none(memory.get());
    Hdf5Handle transfer(parallel_ ? collective_transfer() : H5Pcreate(H5P_DATASET_XFER), H5Pclose);
    if (H5Dread(set.get(), native_type<T>(), memory.get(), space.get(), transfer.get(),
                sorted_data.data()) < 0)
        fail("cannot read dataset " + name);
    std::vector<T> data(sorted_data.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        for (std::size_t k = 0; k < columns; ++k)
            data[order[i] * columns + k] = sorted_data[i * columns + k];
    return data;
}

namespace {
Hdf5Handle open_object(hid_t file, const std::string& object) {
    return {H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose};
}
} // namespace

void Hdf5File::write_attribute(const std::string& object, const std::string& name,
                               double value) const {
    guarded([&] {
        Hdf5Handle target = open_object(id(), object);
        Hdf5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Hdf5Handle attribute(H5Acreate2(target.get(), name.c_str(), H5T_NATIVE_DOUBLE, space.get(),
                                        H5P_DEFAULT, H5P_DEFAULT),
                             H5Aclose);
        if (attribute.get() < 0 || H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0)
            fail("cannot write attribute " + object + ":" + name);
    });
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name,
                               long long value) const {
    guarded([&] {
        Hdf5Handle target = open_object(id(), object);
        Hdf5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Hdf5Handle attribute(H5Acreate2(target.get(), name.c_str(), H5T_NATIVE_LLONG, space.get(),
                                        H5P_DEFAULT, H5P_DEFAULT),
                             H5Aclose);
        if (attribute.get() < 0 || H5Awrite(attribute.get(), H5T_NATIVE_LLONG, &value) < 0)
            fail("cannot write attribute " + object + ":" + name);
    });
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name,
                               const std::string& value) const {
    guarded([&] {
        Hdf5Handle target = open_object(id(), object);
        Hdf5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(type.get(), std::max<std::size_t>(value.size(), 1));
        Hdf5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Hdf5Handle attribute(H5Acreate2(target.get(), name.c_str(), type.get(), space.get(),
                                        H5P_DEFAULT, H5P_DEFAULT),
                             H5Aclose);
        std::string padded = value.empty() ? std::string(1, '\0') : value;
        if (attribute.get() < 0 || H5Awrite(attribute.get(), type.get(), padded.data()) < 0)
            fail("cannot write attribute " + object + ":" + name);
    });
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name,
                               const std::vector<double>& values) const {
    guarded([&] {
        Hdf5Handle target = open_object(id(), object);
        const hsize_t count = values.size();
        Hdf5Handle space(H5Screate_simple(1, &count, nullptr), H5Sclose);
        Hdf5Handle attribute(H5Acreate2(target.get(), name.c_str(), H5T_NATIVE_DOUBLE, space.get(),
                                        H5P_DEFAULT, H5P_DEFAULT),
                             H5Aclose);
        if (attribute.get() < 0 || H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, values.data()) < 0)
            fail("cannot write attribute " + object + ":" + name);
    });
}

double Hdf5File::read_double_attribute(const std::string& object, const std::string& name) const {
    Hdf5Handle attribute(
        H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    double value = 0.0;
    if (attribute.get() < 0 || H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0)
        fail("missing attribute " + object + ":" + name);
    return value;
}

std::vector<double> Hdf5File::read_double_attributes(const std::string& object,
                                                     const std::string& name) const {
    Hdf5Handle attribute(
        H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (attribute.get() < 0) fail("missing attribute " + object + ":" + name);
    Hdf5Handle space(H5Aget_space(attribute.get()), H5Sclose);
    std::vector<double> values(std::size_t(H5Sget_simple_extent_npoints(space.get())));
    if (!values.empty() && H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, values.data()) < 0)
        fail("cannot read attribute " + object + ":" + name);
    return values;
}

bool Hdf5File::has_attribute(const std::string& object, const std::string& name) const {
    return H5Aexists_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

long long Hdf5File::read_integer_attribute(const std::string& object,
                                           const std::string& name) const {
    Hdf5Handle attribute(
        H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    long long value = 0;
    if (attribute.get() < 0 || H5Aread(attribute.get(), H5T_NATIVE_LLONG, &value) < 0)
        fail("missing attribute " + object + ":" + name);
    return value;
}

std::string Hdf5File::read_string_attribute(const std::string& object,
                                            const std::string& name) const {
    Hdf5Handle attribute(
        H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (attribute.get() < 0) fail("missing attribute " + object + ":" + name);
    Hdf5Handle type(H5Aget_type(attribute.get()), H5Tclose);
    std::string value(H5Tget_size(type.get()), '\0');
    if (H5Aread(attribute.get(), type.get(), value.data()) < 0)
        fail("cannot read attribute " + name);
    value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
    return value;
}

void Hdf5File::write_strings(const std::string& name,
                             const std::vector<std::string>& values) const {
    // Stored as one NUL-separated byte array: simple to read from C++ and h5py alike.
    std::vector<std::uint8_t> bytes;
    for (const std::string& value : values) {
        bytes.insert(bytes.end(), value.begin(), value.end());
        bytes.push_back(0);
    }
    write<std::uint8_t>(name, bytes);
}

std::vector<std::string> Hdf5File::read_strings(const std::string& name) const {
    const auto bytes = read<std::uint8_t>(name);
    std::vector<std::string> values;
    std::string current;
    for (std::uint8_t byte : bytes) {
        if (byte == 0)
            values.push_back(std::move(current)), current.clear();
        else
            current.push_back(char(byte));
    }
    return values;
}

#define SPINFLEX_INSTANTIATE(T)                                                                    \
    template void Hdf5File::write<T>(const std::string&, std::span<const T>, std::size_t) const;   \
    template std::vector<T> Hdf5File::read<T>(const std::string&) const;                           \
    template void Hdf5File::write_rows<T>(const std::string&, std::size_t, std::size_t,            \
                                          std::span<const std::int64_t>, std::span<const T>)       \
        const;                                                                                     \
    template void Hdf5File::write_row_runs<T>(                                                     \
        const std::string&, std::size_t, std::span<const std::int64_t>,                            \
        std::span<const std::int64_t>, std::span<const T>) const;                                  \
    template std::vector<T> Hdf5File::read_rows<T>(const std::string&,                             \
                                                   std::span<const std::int64_t>) const;
SPINFLEX_INSTANTIATE(double)
SPINFLEX_INSTANTIATE(std::int32_t)
SPINFLEX_INSTANTIATE(std::int64_t)
SPINFLEX_INSTANTIATE(std::uint8_t)
#undef SPINFLEX_INSTANTIATE

} // namespace spinflex
