#include "parallel/communicator.hpp"

#include "core/error.hpp"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>

namespace spinflex {
namespace {

template <class T> MPI_Datatype mpi_type();
template <> MPI_Datatype mpi_type<double>() {
    return MPI_DOUBLE;
}
template <> MPI_Datatype mpi_type<std::int32_t>() {
    return MPI_INT32_T;
}
template <> MPI_Datatype mpi_type<std::int64_t>() {
    return MPI_INT64_T;
}
template <> MPI_Datatype mpi_type<std::uint8_t>() {
    return MPI_UINT8_T;
}
template <> MPI_Datatype mpi_type<char>() {
    return MPI_CHAR;
}

void check(int code, const char* call) {
    if (code != MPI_SUCCESS) throw Error(std::string("MPI call failed: ") + call);
}

} // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) MPI_Init(&argc, &argv);
    // Errors come back as codes and become exceptions, which end the job in main.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
}

MpiSession::~MpiSession() {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Finalize();
}

Communicator Communicator::world() {
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return Communicator(rank, size);
}

double Communicator::sum(double value) const {
    double result = 0.0;
    check(MPI_Allreduce(&value, &result, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD), "Allreduce");
    return result;
}
double Communicator::max(double value) const {
    double result = 0.0;
    check(MPI_Allreduce(&value, &result, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD), "Allreduce");
    return result;
}
double Communicator::min(double value) const {
    double result = 0.0;
    check(MPI_Allreduce(&value, &result, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD), "Allreduce");
    return result;
}
long long Communicator::sum(long long value) const {
    long long result = 0;
    check(MPI_Allreduce(&value, &result, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD), "Allreduce");
    return result;
}
long long Communicator::max(long long value) const {
    long long result = 0;
    check(MPI_Allreduce(&value, &result, 1, MPI_LONG_LONG, MPI_MAX, MPI_COMM_WORLD), "Allreduce");
    return result;
}
void Communicator::sum_in_place(std::span<double> values) const {
    check(MPI_Allreduce(MPI_IN_PLACE, values.data(), int(values.size()), MPI_DOUBLE, MPI_SUM,
                        MPI_COMM_WORLD),
          "Allreduce");
}
void Communicator::max_in_place(std::span<double> values) const {
    check(MPI_Allreduce(MPI_IN_PLACE, values.data(), int(values.size()), MPI_DOUBLE, MPI_MAX,
                        MPI_COMM_WORLD),
          "Allreduce");
}
void Communicator::barrier() const {
    check(MPI_Barrier(MPI_COMM_WORLD), "Barrier");
}

bool Communicator::any(bool flag) const {
    int local = flag ? 1 : 0, result = 0;
    check(MPI_Allreduce(&local, &result, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD), "Allreduce");
    return result != 0;
}

template <class T> void Communicator::broadcast(std::vector<T>& values, int root) const {
    long long count = static_cast<long long>(values.size());
    check(MPI_Bcast(&count, 1, MPI_LONG_LONG, root, MPI_COMM_WORLD), "Bcast");
    values.resize(std::size_t(count));
    if (count > 0)
        check(MPI_Bcast(values.data(), int(count), mpi_type<T>(), root, MPI_COMM_WORLD), "Bcast");
}

void Communicator::broadcast(std::string& text, int root) const {
    std::vector<char> buffer(text.begin(), text.end());
    broadcast(buffer, root);
    text.assign(buffer.begin(), buffer.end());
}

template <class T>
void Communicator::send(const std::vector<T>& values, int destination, int tag) const {
    long long count = static_cast<long long>(values.size());
    check(MPI_Send(&count, 1, MPI_LONG_LONG, destination, tag, MPI_COMM_WORLD), "Send");
    if (count > 0)
        check(MPI_Send(values.data(), int(count), mpi_type<T>(), destination, tag, MPI_COMM_WORLD),
              "Send");
}

template <class T> std::vector<T> Communicator::receive(int source, int tag) const {
    long long count = 0;
    check(MPI_Recv(&count, 1, MPI_LONG_LONG, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "Recv");
    std::vector<T> values(static_cast<std::size_t>(count));
    if (count > 0)
        check(MPI_Recv(values.data(), int(count), mpi_type<T>(), source, tag, MPI_COMM_WORLD,
                       MPI_STATUS_IGNORE),
              "Recv");
    return values;
}

template <class T> std::vector<T> Communicator::all_gather(const std::vector<T>& values) const {
    int count = int(values.size());
    std::vector<int> counts(size_), offsets(size_ + 1, 0);
    check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
          "Allgather");
    for (int r = 0; r < size_; ++r)
        offsets[r + 1] = offsets[r] + counts[r];
    std::vector<T> result(std::size_t(offsets[size_]));
    check(MPI_Allgatherv(values.data(), count, mpi_type<T>(), result.data(), counts.data(),
                         offsets.data(), mpi_type<T>(), MPI_COMM_WORLD),
          "Allgatherv");
    return result;
}

template <class T>
std::vector<std::vector<T>>
Communicator::all_to_all(const std::vector<std::vector<T>>& values) const {
    std::vector<int> send_counts(size_), receive_counts(size_), send_offsets(size_ + 1, 0),
        receive_offsets(size_ + 1, 0);
    for (int r = 0; r < size_; ++r)
        send_counts[r] = int(values[r].size());
    check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT,
                       MPI_COMM_WORLD),
          "Alltoall");
    std::vector<T> send_buffer;
    for (int r = 0; r < size_; ++r) {
        send_offsets[r + 1] = send_offsets[r] + send_counts[r];
        receive_offsets[r + 1] = receive_offsets[r] + receive_counts[r];
        send_buffer.insert(send_buffer.end(), values[r].begin(), values[r].end());
    }
    std::vector<T> receive_buffer(std::size_t(receive_offsets[size_]));
    check(MPI_Alltoallv(send_buffer.data(), send_counts.data(), send_offsets.data(), mpi_type<T>(),
                        receive_buffer.data(), receive_counts.data(), receive_offsets.data(),
                        mpi_type<T>(), MPI_COMM_WORLD),
          "Alltoallv");
    std::vector<std::vector<T>> result(size_);
    for (int r = 0; r < size_; ++r)
        result[r].assign(receive_buffer.begin() + receive_offsets[r],
                         receive_buffer.begin() + receive_offsets[r + 1]);
    return result;
}

#define SPINFLEX_INSTANTIATE(T)                                                                    \
    template void Communicator::broadcast<T>(std::vector<T>&, int) const;                          \
    template void Communicator::send<T>(const std::vector<T>&, int, int) const;                    \
    template std::vector<T> Communicator::receive<T>(int, int) const;                              \
    template std::vector<T> Communicator::all_gather<T>(const std::vector<T>&) const;              \
    template std::vector<std::vector<T>> Communicator::all_to_all<T>(                              \
        const std::vector<std::vector<T>>&) const;
SPINFLEX_INSTANTIATE(double)
SPINFLEX_INSTANTIATE(std::int32_t)
SPINFLEX_INSTANTIATE(std::int64_t)
SPINFLEX_INSTANTIATE(std::uint8_t)
SPINFLEX_INSTANTIATE(char)
#undef SPINFLEX_INSTANTIATE

void abort_job(const std::string& message, int exit_code) {
    int initialised = 0, finalised = 0, rank = 0, size = 1;
    MPI_Initialized(&initialised);
    MPI_Finalized(&finalised);
    const bool running = initialised && !finalised;
    if (running) {
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
    if (size > 1)
        std::fprintf(stderr, "spinflex: error (rank %d): %s\n", rank, message.c_str());
    else
        std::fprintf(stderr, "spinflex: error: %s\n", message.c_str());
    std::fflush(stderr);
    if (running && size > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
    if (running) MPI_Finalize();
    std::exit(exit_code);
}

} // namespace spinflex
