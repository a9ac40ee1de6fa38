#include "parallel/halo_exchange.hpp"

#include "core/error.hpp"

#include <mpi.h>

#include <algorithm>
#include <unordered_map>

namespace spinflex {

HaloExchange::HaloExchange(const Communicator& communicator,
                           std::span<const std::int64_t> global_ids, std::span<const int> owners) {
    const int ranks = communicator.size(), me = communicator.rank();
    std::vector<std::vector<std::int64_t>> requests(ranks);
    std::vector<std::vector<std::int32_t>> receive_items(ranks);
    std::unordered_map<std::int64_t, std::int32_t> owned_local;
    for (std::size_t i = 0; i < global_ids.size(); ++i) {
        if (owners[i] == me) {
            owned_local.emplace(global_ids[i], std::int32_t(i));
        } else {
            if (owners[i] < 0 || owners[i] >= ranks) throw Error("halo set-up: invalid owner rank");
            requests[owners[i]].push_back(global_ids[i]);
            receive_items[owners[i]].push_back(std::int32_t(i));
            ++ghost_count_;
        }
    }
    const auto asked = communicator.all_to_all(requests);
    for (int r = 0; r < ranks; ++r) {
        if (asked[r].empty() && receive_items[r].empty()) continue;
        Neighbour neighbour{r, {}, std::move(receive_items[r])};
        for (std::int64_t id : asked[r]) {
            const auto it = owned_local.find(id);
            if (it == owned_local.end())
                throw Error("halo set-up: rank " + std::to_string(r) + " asks for item " +
                            std::to_string(id) + " which rank " + std::to_string(me) +
                            " does not own");
            neighbour.send_items.push_back(it->second);
        }
        neighbours_.push_back(std::move(neighbour));
    }
    send_buffers_.resize(neighbours_.size());
    receive_buffers_.resize(neighbours_.size());
}

void HaloExchange::exchange(std::span<double> field, int components) const {
    const std::size_t count = neighbours_.size();
    std::vector<MPI_Request> requests(2 * count);
    for (std::size_t n = 0; n < count; ++n) {
        const Neighbour& neighbour = neighbours_[n];
        receive_buffers_[n].resize(neighbour.receive_items.size() * components);
        MPI_Irecv(receive_buffers_[n].data(), int(receive_buffers_[n].size()), MPI_DOUBLE,
                  neighbour.rank, 7, MPI_COMM_WORLD, &requests[n]);
    }
    for (std::size_t n = 0; n < count; ++n) {
        const Neighbour& neighbour = neighbours_[n];
        std::vector<double>& buffer = send_buffers_[n];
        buffer.resize(neighbour.send_items.size() * components);
        double* out = buffer.data();
        for (std::int32_t item : neighbour.send_items)
            for (int k = 0; k < components; ++k)
                *out++ = field[std::size_t(item) * components + k];
        MPI_Isend(buffer.data(), int(buffer.size()), MPI_DOUBLE, neighbour.rank, 7, MPI_COMM_WORLD,
                  &requests[count + n]);
    }
    if (MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE) != MPI_SUCCESS)
        throw Error("halo exchange failed");
    for (std::size_t n = 0; n < count; ++n) {
        const double* in = receive_buffers_[n].data();
        for (std::int32_t item : neighbours_[n].receive_items)
            for (int k = 0; k < components; ++k)
                field[std::size_t(item) * components + k] = *in++;
    }
}

} // namespace spinflex
