#pragma once
// A symmetric operator described block row by block row, for a backend that builds its own
// (distributed) matrix and never needs an assembled copy: each process describes its blocks (a
// particle's unknowns, say) and computes a block row when asked. assembly/BlockRows implements it
// from the bond law; solvers/PetscSolver fills its matrix from it.
#include <cstddef>
#include <cstdint>

namespace bdem {

class BlockRowSource {
public:
  virtual ~BlockRowSource() = default;

  /// Components per block (every block has the same number).
  virtual int block_size() const = 0;
  /// Blocks this process describes, numbered locally 0 .. blocks() - 1.
  virtual std::size_t blocks() const = 0;
  /// The blocks that block p couples to, in increasing local number (p itself is not listed).
  virtual int degree(std::size_t p) const = 0;
  virtual const std::int32_t* neighbours(std::size_t p) const = 0;
  /// Whether component c of block p is an unknown of the system. A component that is not (pinned,
  /// eliminated) has a zero row and column in row(). The system's unknowns are numbered block by
  /// block, a block's in component order: the numbering of every vector in the unknowns.
  virtual bool unknown(std::size_t p, int c) const = 0;
  /// Block row p, row-major: block_size() rows of block_size() * (1 + degree(p)) values, the
  /// diagonal block first, then one block per neighbour in the order of neighbours(p):
  /// out[r * bs * (1 + degree) + k * bs + c] = K(component r of p, component c of block k).
  /// Safe to call for different p from several threads at once.
  virtual void row(std::size_t p, double* out) const = 0;
};

} // namespace bdem
