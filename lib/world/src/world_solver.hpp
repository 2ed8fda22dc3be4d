#pragma once
/// \file world_solver.hpp
/// Bullet's multibody sequential-impulse solver with two of its stages done the cheap way for the
/// robot (private to the world; README "World speed and accuracy").
///
/// - Contact rows (`contact_rows`): a contact of one of the robot's colliders with a static,
///   non-rigid object (the ground, flat or a heightfield) gets Bullet's normal row and its two
///   friction rows, the same formulas, but the tree's response to a unit impulse along each row
///   comes from the joint-space mass matrix (JointResponse::Respond, one matrix per step) instead
///   of one articulated pass over the tree per row (about 10 000 instructions each).
/// - Compact iterations (`compact_iterations`): the same projected Gauss–Seidel sweeps, in
///   Bullet's order with Bullet's clamping (servo and limit rows, normal rows, friction cones),
///   over each row's Jacobian kept as its nonzero entries (one for a servo row, at most nine for a
///   contact on a leg) instead of the whole velocity vector, and the tree's velocity change
///   written once per sweep instead of once per row. The float operations are Bullet's in
///   Bullet's order (a sum over the nonzero entries equals the sum over all of them), so the walk
///   is bit-identical to Bullet's iterations (`WorldSolver` tests).
///
/// Anything else goes through Bullet's own code: contacts between two multibodies or with rigid
/// bodies, rolling or spinning friction, a point with its own ERP, CFM or stiffness, anisotropic
/// friction, cached friction directions; and the iterations of a group with rigid bodies or
/// torsional friction rows.

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <cstdint>
#include <vector>

namespace gaitgen::world {

class JointResponse;

/// A near callback of the collision dispatcher (btCollisionDispatcher::setNearCallback) that
/// leaves out a pair of a flat ground (a static plane facing +z) and a collider whose bounding box
/// is more than Bullet's contact breaking threshold above it and whose pair has no contact point
/// yet: Bullet's narrow phase would find no point there and change nothing, so the walk is
/// bit-identical (`GroundPairs` test); every other pair, and a pair's first pass (which creates
/// its algorithm and manifolds, in Bullet's order), goes to Bullet's defaultNearCallback. The
/// robot's body, coxae and femurs are clear of the ground for most of a walk.
void SkipDistantGroundPairs(btBroadphasePair& pair, btCollisionDispatcher& dispatcher, const btDispatcherInfo& info);
/// Reserves the callback's scratch for this thread (call before walking: no allocation after).
void ReserveGroundPairScratch();

class WorldSolver final : public btMultiBodyConstraintSolver {
 public:
  struct Options {
    bool contact_rows = true;
    bool compact_iterations = true;
  };
  explicit WorldSolver(Options options) : options_(options) {}

  /// The joint-space response of `body` (contact rows of other multibodies stay Bullet's).
  void SetResponse(const btMultiBody* body, JointResponse* response) {
    body_ = body;
    response_ = response;
  }

  /// Manifolds converted by the contact rows here and by Bullet, since construction (for the tests).
  long own_manifolds() const { return own_manifolds_; }
  long bullet_manifolds() const { return bullet_manifolds_; }
  /// Solver sweeps run compact and by Bullet, since construction (for the tests).
  long compact_sweeps() const { return compact_sweeps_; }
  long bullet_sweeps() const { return bullet_sweeps_; }

 protected:
  void convertContacts(btPersistentManifold** manifolds, int count, const btContactSolverInfo& info) override;
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                                        int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info, btIDebugDraw* debug) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                                int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                                const btContactSolverInfo& info, btIDebugDraw* debug) override;

 private:
  /// One side of a compact row: the nonzero Jacobian entries [first, first + count) of the pools,
  /// the tree's response and its slot of the solver's velocity changes.
  struct Side {
    const btScalar* response = nullptr;
    btScalar* velocity = nullptr;
    int ndof = 0, first = 0, count = 0;
  };
  struct Compact {
    btMultiBodySolverConstraint* row = nullptr;
    Side a, b;
  };
  /// A multibody the rows act on, and its slot of the solver's velocity changes.
  struct Tree {
    btMultiBody* body = nullptr;
    int slot = 0;
  };

  bool ConvertOwnContact(btPersistentManifold& manifold, const btContactSolverInfo& info);
  void SetupContactRow(btMultiBodySolverConstraint& row, btManifoldPoint& point, const btVector3& direction, bool robot_is_a,
                       int link, int fixed_body, bool friction, const btContactSolverInfo& info);
  /// Right-hand side and limits of a contact row, from the robot's `speed` along it and the CFM.
  void SetRightHandSide(btMultiBodySolverConstraint& row, const btManifoldPoint& point, const btVector3& direction,
                        btScalar speed, btScalar cfm, bool friction, const btContactSolverInfo& info);
  /// Bullet's articulated warm start of a contact row (normal rows only), applied to the tree.
  void WarmStart(btMultiBodySolverConstraint& row, const btManifoldPoint& point, btScalar* response, int slot, bool friction,
                 const btContactSolverInfo& info);
  bool BuildCompact();
  void AddSide(Side& side, btMultiBody* body, int jacobian_index, int velocity_index);
  btScalar Dot(const Side& s) const;
  static void Apply(const Side& s, btScalar impulse);
  btScalar Solve(const Compact& c);
  btScalar SolveCone(const Compact& first, const Compact& second);

  Options options_;
  const btMultiBody* body_ = nullptr;
  JointResponse* response_ = nullptr;
  btAlignedObjectArray<btPersistentManifold*> others_;  // scratch: manifolds left to Bullet
  std::vector<Compact> non_contact_, normal_, friction_;
  std::vector<btScalar> values_;        // compact Jacobian entries
  std::vector<std::uint16_t> indices_;  // their places in the velocity vector
  std::vector<Tree> trees_;
  bool compact_ = false;
  long own_manifolds_ = 0, bullet_manifolds_ = 0, compact_sweeps_ = 0, bullet_sweeps_ = 0;
};

}  // namespace gaitgen::world
