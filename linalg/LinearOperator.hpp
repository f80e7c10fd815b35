#pragma once
// A square linear operator known by its action only, y = A x, for a backend that never needs the
// matrix: the DLSM's stiffness applied from the law (assembly/MatrixFreeStiffness), whose
// assembled K would have hundreds of non-zeros per row. Vectors are in the system's unknowns.
namespace bdem {

class LinearOperator {
public:
  virtual ~LinearOperator() = default;
  /// Rows (= columns): the unknowns.
  virtual long size() const = 0;
  /// y = A x; x and y hold size() values each and do not overlap.
  virtual void apply(const double* x, double* y) const = 0;
};

} // namespace bdem
