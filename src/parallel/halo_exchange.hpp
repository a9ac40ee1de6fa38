// Halo (ghost) exchange of cell or node fields with any number of components.
// Set up once from the global ids and owner ranks of a rank's local items; every
// exchange then posts the precomputed non-blocking receives and sends and copies the
// owner's values into the ghosts. Fields are stored item-major: value[item * n + k].
#pragma once

#include "parallel/communicator.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace spinflex {

class HaloExchange {
  public:
    HaloExchange() = default;
    // local_global_ids[i] and local_owner_ranks[i] describe local item i. Collective.
    HaloExchange(const Communicator& communicator, std::span<const std::int64_t> local_global_ids,
                 std::span<const int> local_owner_ranks);

    void exchange(std::span<double> field, int components) const;
    std::size_t ghost_count() const { return ghost_count_; }
    std::size_t neighbour_count() const { return neighbours_.size(); }

  private:
    struct Neighbour {
        int rank;
        std::vector<std::int32_t> send_items;    // my owned items it needs
        std::vector<std::int32_t> receive_items; // my ghosts it owns
    };
    std::vector<Neighbour> neighbours_;
    std::size_t ghost_count_ = 0;
    mutable std::vector<std::vector<double>> send_buffers_, receive_buffers_;
};

} // namespace spinflex
