#pragma once

#include <jig/core/fixture.h>
#include <jig/core/frames.h>
#include <jig/guidance/field.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace jig::guidance {

enum class Mode { kAttractive, kRepulsive, kCommand };

/** One guiding fixture, compiled into the world. */
struct GuideFixture {
  std::string name;
  std::string kind;
  Pairing pairing = Pairing::kPointPoint;
  Mode mode = Mode::kAttractive;
  Feature feature;
  double activation_distance = 0.05;  ///< m
  double k1 = 1e4;                    ///< 1/m^k2
  double k2 = 2;
  double k = 200;                ///< N/m
  double snap_distance = 0.005;  ///< m
  double travel = 0.01;          ///< m, command mode
  std::string action;            ///< command mode
  int tool = -1;                 ///< index into core::KnownTools(), -1: any tool
  std::string context;           ///< fact name, empty: always
  bool context_negated = false;  ///< context "!fact": the fact must not hold
  /** The robot link the fixture rides on (its parent chain ends there), empty: the
   * world. Its `feature` is then `local` placed at the link's latest pose. */
  std::string link;
  Feature local;  ///< the feature in the link's frame (link fixtures only)
};

/** An immutable set of guiding fixtures, compiled from fixtures once, shared with
 * the loop that evaluates it (Guide::Publish). */
class FieldSet {
 public:
  /** The fixtures of `fixtures` that can guide (Point, Line, Path, Surface,
   * ClosestSurface), resolved in the world; others are left out. A live guiding
   * fixture whose world pose cannot be resolved (a missing parent, an unknown
   * link) is left out too, with the reason in `skipped` ("NAME: why"). A fixture
   * whose chain ends at a robot link is placed at that link's pose from `links`
   * and remembers the link, so that Moved() can follow it.
   * @throws std::invalid_argument if a guiding fixture does not validate. */
  static std::shared_ptr<const FieldSet> Compile(const core::FixtureMap& fixtures,
                                                 const core::LinkPoseProvider& links = nullptr,
                                                 std::vector<std::string>* skipped = nullptr);
  /** A set from fixtures compiled elsewhere (tests, benchmarks). */
  static std::shared_ptr<const FieldSet> FromFixtures(std::vector<GuideFixture> fixtures);

  /** This set with every fixture that rides on a robot link placed at the link's
   * pose from `links` (one that `links` does not know stays where it was); the
   * others are unchanged. Allocates: call it from outside Guide::Tick, e.g. as each
   * robot state arrives, and Publish() the result. */
  std::shared_ptr<const FieldSet> Moved(const core::LinkPoseProvider& links) const;
  /** Whether any fixture rides on a robot link. */
  bool moves() const { return moves_; }

  /** Whether fixtures of `kind` can guide the hand. */
  static bool Guides(const std::string& kind);

  const std::vector<GuideFixture>& fixtures() const { return fixtures_; }
  std::size_t size() const { return fixtures_.size(); }
  /** Index of fixture `name`, -1 if it is not in the set. Allocation-free. */
  int Find(const std::string& name) const;

 private:
  std::vector<GuideFixture> fixtures_;
  std::vector<int> by_name_;  // indices sorted by name
  bool moves_ = false;
};

/** @throws std::invalid_argument "a fact name has letters, digits, _ . - only (got \"X\")"
 * unless `name` is a fact name. */
void CheckFactName(const std::string& name);

/** What activation knows besides the tool's position: the tool in the hand and
 * the world-model facts operators set ("hole_has_bolt"). */
struct Conditions {
  int tool = 0;                    ///< index into core::KnownTools()
  std::vector<std::string> facts;  ///< the facts that hold, sorted
  /** @throws std::invalid_argument "unknown tool 'X' (known: ...)". */
  static Conditions ForTool(const std::string& tool);
  bool Holds(const std::string& fact) const;
  /** Sets or clears fact `name`.
   * @throws std::invalid_argument if `name` is not a fact name (letters, digits, _ . -). */
  void SetFact(const std::string& name, bool holds);
};

struct GuideOptions {
  /** Attractive clues fade in over the outer part of the activation distance, from
   * (1 - blend_fraction) T_a to T_a, by a C1 smoothstep (BlendOut). */
  double blend_fraction = 0.2;
  /** s for a fixture to come fully in or go out when its tool or context condition
   * changes: the clue is ramped by a C1 smoothstep over this time, never switched, so
   * that no 1 ms tick changes it by more than 1.5 ms / blend_time_s of its full value. */
  double blend_time_s = 0.3;
  /** m/s: the hand "rests" below this speed (snapping engages only then). */
  double rest_speed = 0.03;
  /** A snap releases once the hand is this many snap distances from the feature. */
  double release_factor = 2.0;
  /** m: the lever arm of orientation clues (rotational stiffness k * lever^2). */
  double orientation_lever = 0.1;
  /** Command fixtures re-arm once the tool is this fraction of their travel back above. */
  double rearm_fraction = 0.5;
};

/** A command fixture fired: which fixture, and when (the tick time given). */
struct CommandFired {
  int fixture = -1;
  double time_s = 0;
};

/** What one tick gives. Its lists point into buffers the guide keeps. */
struct GuideOutput {
  core::Pose hand;       ///< the hand's tool pose, as given (world)
  core::Pose commanded;  ///< the tool pose commanded: the hand's, or the snapped feature
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< N, world, sum of every clue
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< N m, world
  int snapped = -1;                                  ///< fixture index, -1: none
  int nearest = -1;                  ///< the active fixture nearest to the tool, -1: none
  double nearest_distance = 0;       ///< m
  const int* active = nullptr;       ///< indices of the active fixtures
  const double* distance = nullptr;  ///< per fixture of the set: distance (m)
  std::size_t active_count = 0;
  const CommandFired* fired = nullptr;  ///< the command fixtures fired in this tick
  std::size_t fired_count = 0;
  const FieldSet* set = nullptr;  ///< the set the indices refer to (valid until the next tick)
};

/** The guidance loop's core: from the hand's tool pose to clue forces, snapping
 * and command events, over a set of fixtures swapped atomically while it runs.
 *
 * Tick() is meant for a 1 kHz loop: it neither allocates nor frees (a set swapped
 * out is released by the next Publish()). Publish() and SetConditions() may be
 * called from any thread; Tick() and Reset() from one thread at a time. */
class Guide {
 public:
  explicit Guide(GuideOptions options = {});
  ~Guide();
  Guide(const Guide&) = delete;
  Guide& operator=(const Guide&) = delete;

  /** Replaces the fixture set from the next tick on. A fixture kept by name keeps
   * its state (activation, snap, armed button). Thread-safe; allocates. */
  void Publish(std::shared_ptr<const FieldSet> set);
  /** Replaces the tool and facts from the next tick on. Thread-safe; allocates. */
  void SetConditions(Conditions conditions);
  /** The set the next tick uses (the latest published). */
  std::shared_ptr<const FieldSet> set() const;

  /** One tick at time `t_s` (s, non-decreasing) with the hand's tool at `hand`
   * (world) moving at `hand_speed` (m/s). The output is valid until the next tick. */
  const GuideOutput& Tick(const core::Pose& hand, double hand_speed, double t_s);

  /** Forgets activation ramps, snaps and buttons (e.g. when the hand restarts). */
  void Reset();

  const GuideOptions& options() const { return options_; }

 private:
  struct State;
  struct Slot;
  void Adopt(Slot* next);

  GuideOptions options_;
  // The hand-over between Publish/SetConditions and Tick. Tick only try_locks it
  // and moves what it replaces into the retired lists, whose room Publish has
  // reserved, so that Tick never blocks, allocates or frees.
  mutable std::mutex handover_;
  std::unique_ptr<Slot> pending_;
  std::vector<std::unique_ptr<Slot>> retired_;
  std::unique_ptr<const Conditions> pending_conditions_;
  std::vector<std::unique_ptr<const Conditions>> retired_conditions_;
  std::shared_ptr<const FieldSet> latest_;
  // The tick's own.
  std::unique_ptr<Slot> current_;
  std::unique_ptr<const Conditions> conditions_;
  GuideOutput out_;
  double last_t_ = 0;
  bool started_ = false;
};

}  // namespace jig::guidance
