#pragma once
// The DLSM's dynamic part for the explicit solver (bonds.law = "dlsm", energy-consistent reading;
// interactions/dlsm). Small strain, as the static solve: the bonds' forces are the gradient of
// the same energy, 1/2 kn u_n^2 + 1/2 ks |u_s|^2 per bond, at the current displacements, so a
// damped run comes to rest at the static answer and the cross-check compares the same model.
//
// Data layout for speed: four passes over contiguous arrays, each parallel (static schedule), no
// atomics, no per-bond tuples (a bond's tuple has up to 30 particles, which the static assembly
// can afford and a step cannot):
//   1. particles: the local strain [eps]_p = sym(sum over p's cloud of u_q w_pq^T);
//   2. bonds: u_n, u_s from the two ends' strains (Eq. 25-27), the normal force kn u_n and the
//      bond's dual stress S_b = ks l sym(u_s n^T) (the gradient of its shear energy in
//      [eps]_bond);
//   3. particles: sigma_p = 1/2 sum of S_b over p's bonds (d E / d [eps]_p);
//   4. particles: f_p = sum over p's bonds of +-kn u_n n  -  sum over the clouds holding p of
//      sigma_q w_qp (the chain rule through the least squares; the transposed cloud lists are
//      built once).
// The forces act where the static interaction's action says (tested: f = -action to round-off).
#include <cstdint>
#include <vector>

#include "interactions/Interaction.hpp"
#include "interactions/pair_bonds.hpp"
#include "model/Model.hpp"

namespace bdem {

class DlsmDynamics final : public DynamicBonds {
public:
  /// The model's bonds, unloaded; the model must outlive it. std::invalid_argument as DlsmBonds.
  explicit DlsmDynamics(const Model& m);

  std::string style() const override { return "dlsm"; }
  /// The forces at u(n+1) (velocities unused: the law is elastic, small strain). Returns the
  /// bonds' energy at the step's start n.
  double update(const MotionState& s, double dt) override;
  /// (fx, fy, fz) per particle.
  void gather(std::size_t p0, std::size_t p1, double* f) const override;
  void save(SavedState& out) const override;
  void restore(const SavedState& in) override;

  /// The forces follow from the displacements: those of s (F, the static solve's, agree).
  void start_from(const MotionState& s, const std::vector<BondForce>& F) override;
  std::vector<BondForce> forces() const override;
  const std::vector<BondBreak>& broken() const override { return broken_; }
  std::size_t broken_count() const override { return 0; }
  std::size_t newly_broken() const override { return 0; }
  double breakage_energy() const override { return 0; }
  double mean_force() const override { return mean_force_; }
  bool joins(std::int32_t a, std::int32_t b) const override {
    return inc_.joins(a, b, bi_, bj_, broken_);
  }

  /// K = sum over bonds of B_b^T D_b B_b (D_b = diag(kn, ks, ks, ks) on u_n and the three
  /// components of u_s), B_b built from the two clouds' weights one bond at a time: each
  /// particle's own 3 x 3 block summed with its signs, the blocks between particles bounded by
  /// |K_b| <= |B_b|^T |D_b| |B_b| entry by entry (bond b adds |D_ii| |B_ir| times the sum over
  /// the other particles' free columns c of |B_ic| to row r). Memory O(particles); never below
  /// Gershgorin's bound on the assembled K (the triangle inequality), so as safe.
  bool add_stiffness_bound(const std::uint8_t* free, double* rows) const override;

private:
  double compute(const MotionState& s); // passes 1-4 at s.u; returns the bonds' energy there

  std::size_t n_, m_;
  double kn_, ks_;
  std::vector<std::int32_t> bi_, bj_;
  std::vector<double> normal_, length_; // 3 per bond, 1 per bond
  std::vector<long> cloud_ptr_;         // particle p's cloud: w_pq, q = cloud_id_
  std::vector<std::int32_t> cloud_id_;
  std::vector<double> cloud_w_;
  std::vector<long> held_ptr_; // the clouds holding particle p: q = held_id_, w_qp = held_w_
  std::vector<std::int32_t> held_id_;
  std::vector<double> held_w_;
  BondIncidence inc_;
  std::vector<double> eps_, sigma_; // 6 per particle: xx yy zz xy yz xz
  std::vector<double> fn_, fs_, S_; // per bond: kn u_n; ks u_s (3); S_b (6)
  std::vector<double> force_;       // 3 per particle
  std::vector<BondBreak> broken_;   // none, always
  double energy_ = 0, mean_force_ = 0;
};

} // namespace bdem
