// The parallel module: the only place (with partition/) that calls MPI. The rest of
// spinflex talks to it through Communicator (reductions, broadcasts, point-to-point
// vectors) and HaloExchange. MpiSession initialises and finalises MPI (RAII);
// abort_job ends every rank with one message, so no rank hangs when another fails.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace spinflex {

class MpiSession {
  public:
    MpiSession(int& argc, char**& argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
};

class Communicator {
  public:
    static Communicator world();
    int rank() const { return rank_; }
    int size() const { return size_; }
    bool is_root() const { return rank_ == 0; }

    double sum(double value) const;
    double max(double value) const;
    double min(double value) const;
    long long sum(long long value) const;
    long long max(long long value) const;
    void sum_in_place(std::span<double> values) const;
    void max_in_place(std::span<double> values) const;
    void barrier() const;

    // Vectors of double, int32, int64, uint8 and char (strings).
    template <class T> void broadcast(std::vector<T>& values, int root = 0) const;
    template <class T> void send(const std::vector<T>& values, int destination, int tag) const;
    template <class T> std::vector<T> receive(int source, int tag) const;
    // Every rank's values, concatenated in rank order, on every rank.
    template <class T> std::vector<T> all_gather(const std::vector<T>& values) const;
    // values[r] goes to rank r; returns what every rank sent to this one, in rank order.
    template <class T>
    std::vector<std::vector<T>> all_to_all(const std::vector<std::vector<T>>& values) const;

    void broadcast(std::string& text, int root = 0) const;
    // True on every rank when any rank passes true (to fail collectively).
    bool any(bool flag) const;

  private:
    Communicator(int rank, int size) : rank_(rank), size_(size) {}
    int rank_ = 0, size_ = 1;
};

// Prints "spinflex: error (rank R): message" on stderr and ends every rank.
[[noreturn]] void abort_job(const std::string& message, int exit_code = 1);

} // namespace spinflex
