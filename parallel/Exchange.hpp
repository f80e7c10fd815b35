#pragma once
// How the ranks of a distributed run talk, as far as building a model needs: the random packing,
// its bonds and the parts are built by a few collective steps over these operations. The MPI
// implementation lives with the rest of the MPI start-up (parallel/petsc_runtime.hpp,
// mpi_exchange()); OneRank serves a run on its own, and the tests run several ranks as threads.
//
// Every operation is collective: every rank calls it, in the same order.
#include <vector>

namespace bdem {

class Exchange {
public:
  virtual ~Exchange() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  /// In place over all ranks: v[k] becomes the sum (max) of every rank's v[k].
  virtual void sum(double* v, int n) = 0;
  virtual void max(double* v, int n) = 0;
  /// Every rank's value, in rank order.
  virtual std::vector<double> allgather(double value) = 0;
  /// to[d] goes to rank d; returns what each rank sent here, indexed by source rank.
  virtual std::vector<std::vector<double>>
  alltoallv(const std::vector<std::vector<double>>& to) = 0;
  /// Sends `send` to rank `dest` and returns what rank `source` sent here; -1 for no
  /// destination (nothing sent) or no source (nothing received, an empty result).
  virtual std::vector<double> sendrecv(int dest, const std::vector<double>& send, int source) = 0;

  double max(double v) {
    max(&v, 1);
    return v;
  }
  double sum(double v) {
    sum(&v, 1);
    return v;
  }
};

/// A run on its own: every operation is the identity.
class OneRank final : public Exchange {
public:
  int rank() const override { return 0; }
  int ranks() const override { return 1; }
  void sum(double*, int) override {}
  void max(double*, int) override {}
  std::vector<double> allgather(double value) override { return {value}; }
  std::vector<std::vector<double>> alltoallv(const std::vector<std::vector<double>>& to) override {
    return to;
  }
  std::vector<double> sendrecv(int dest, const std::vector<double>& send, int source) override {
    return dest == 0 && source == 0 ? send : std::vector<double>{};
  }
  using Exchange::max;
  using Exchange::sum;
};

} // namespace bdem
