// What the instability tests share: a small DLSM block between UCS platens, the text of a
// refused solve, and the dense spectrum that checks both diagnoses (tests/test_instability.cpp,
// tests/test_matrix_free_instability.cpp).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <string>

#include "assembly/assemble_stiffness.hpp"
#include "statics/StaticSolve.hpp"
#include "tests/builders.hpp"

namespace bdem::test {

// A 4 x 6 x 4 block between UCS platens, pinned against the rigid modes the platens leave.
struct PressedBlock {
  Model m;
  DofMap dofs;
  explicit PressedBlock(double r) : m(test::cubic_dlsm_model(4, 6, 4, r)), dofs(0, m.layout, 0) {
    test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
    dofs = test::pressed_cubic_dofs(m, 4, 6, 4);
  }
  // Its K and that K's eigenvalues and vectors (dense).
  SymmetricMatrix K() const {
    StiffnessAssembler a(m, dofs);
    a.assemble();
    return a.matrix();
  }
  static Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(const SymmetricMatrix& K) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(K.n, K.n);
    for (long c = 0; c < K.n; ++c)
      for (long k = K.colptr[c]; k < K.colptr[c + 1]; ++k)
        D(K.rowind[k], c) = D(c, K.rowind[k]) = K.values[k];
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D);
  }
};

// The ModelError's text of a solve that must refuse the model.
template <class Solve>
std::string refusal(Solve solve) {
  try {
    solve();
    ADD_FAILURE() << "an unstable model was solved";
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

// The dense lowest eigenvalue of the pressed block at ks/kn = r, over the largest.
inline double lowest_at(double r) {
  const PressedBlock p(r);
  const auto es = PressedBlock::eigen(p.K());
  return es.eigenvalues()[0] / es.eigenvalues().maxCoeff();
}

} // namespace bdem::test
