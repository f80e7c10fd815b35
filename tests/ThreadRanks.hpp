#pragma once
// Several ranks as threads of one process, for testing distributed algorithms without mpirun:
// each thread gets an Exchange whose collectives meet at a barrier. A rank that throws stops at
// once; the others then fail the test at their next collective rather than wait for ever.
#include <atomic>
#include <barrier>
#include <exception>
#include <functional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "parallel/Exchange.hpp"

namespace bdem::test {

class ThreadRanks {
public:
  /// Runs f(exchange) on `ranks` threads; rethrows the first exception any of them threw.
  static void run(int ranks, const std::function<void(Exchange&)>& f) {
    Shared shared(ranks);
    std::vector<std::exception_ptr> error(ranks);
    std::atomic<int> first{-1}; // the rank that failed first: the others only followed it
    std::vector<std::thread> threads;
    for (int r = 0; r < ranks; ++r)
      threads.emplace_back([&, r] {
        Rank me(shared, r);
        try {
          f(me);
        } catch (...) {
          error[r] = std::current_exception();
          int none = -1;
          first.compare_exchange_strong(none, r);
          shared.failed = true;
          shared.barrier.arrive_and_drop();
        }
      });
    for (auto& t : threads)
      t.join();
    if (first >= 0) std::rethrow_exception(error[first]);
  }

private:
  struct Shared {
    explicit Shared(int n)
        : ranks(n), barrier(n), box(n, std::vector<std::vector<double>>(n)), values(n),
          dest(n, -1) {}
    int ranks;
    std::barrier<> barrier;
    std::atomic<bool> failed{false};
    std::vector<std::vector<std::vector<double>>> box; // [source][destination]
    std::vector<std::vector<double>> values;           // per rank, for reductions
    std::vector<int> dest;                             // of each rank's sendrecv
  };

  class Rank final : public Exchange {
  public:
    Rank(Shared& s, int rank) : s_(s), rank_(rank) {}
    int rank() const override { return rank_; }
    int ranks() const override { return s_.ranks; }
    void sum(double* v, int n) override {
      reduce(v, n, [](double a, double b) { return a + b; });
    }
    void max(double* v, int n) override {
      reduce(v, n, [](double a, double b) { return a > b ? a : b; });
    }
    std::vector<double> allgather(double value) override {
      s_.values[rank_] = {value};
      wait();
      std::vector<double> all;
      for (const auto& v : s_.values)
        all.push_back(v.at(0));
      wait();
      return all;
    }
    std::vector<std::vector<double>>
    alltoallv(const std::vector<std::vector<double>>& to) override {
      s_.box[rank_] = to;
      wait();
      std::vector<std::vector<double>> from(s_.ranks);
      for (int q = 0; q < s_.ranks; ++q)
        from[q] = s_.box[q][rank_];
      wait();
      return from;
    }
    std::vector<double> sendrecv(int dest, const std::vector<double>& send, int source) override {
      s_.dest[rank_] = dest;
      if (dest >= 0) s_.box[rank_][dest] = send;
      wait();
      std::vector<double> in;
      if (source >= 0) {
        if (s_.dest[source] != rank_)
          throw std::logic_error("sendrecv: rank " + std::to_string(source) +
                                 " sent nothing to rank " + std::to_string(rank_));
        in = s_.box[source][rank_];
      }
      wait();
      return in;
    }
    using Exchange::max;
    using Exchange::sum;

  private:
    template <class Op>
    void reduce(double* v, int n, Op op) {
      s_.values[rank_].assign(v, v + n);
      wait();
      for (int k = 0; k < n; ++k) {
        double acc = s_.values[0].at(k);
        for (int q = 1; q < s_.ranks; ++q)
          acc = op(acc, s_.values[q].at(k));
        v[k] = acc;
      }
      wait();
    }
    void wait() {
      s_.barrier.arrive_and_wait();
      if (s_.failed) throw std::runtime_error("another rank failed");
    }
    Shared& s_;
    int rank_;
  };
};

} // namespace bdem::test
