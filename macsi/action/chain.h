#pragma once
/// Complex actions as data: a chain lists its steps, elementary ones (`do: reach`) or other
/// chains (`chain: take`), and how their parameters flow from the request through expressions
/// (macsi/action/expression.h). A new chain needs no new control code.
///
/// YAML form (the built-in library, DefaultChainsYaml(), is the reference):
///
///   chains:
///     - name: push_left
///       doc: reach beside the object, move the hand along +y, withdraw
///       params:                   # defaults, overridable by ActionRequest::params
///         stroke: 0.08            # numbers or expressions
///       arm_y: target.y + 0.05    # the y whose sign chooses the arm (default target.y)
///       let:                      # derived values, evaluated in order when the chain starts
///         - start: vec(target.x, target.y - gap, push_height)
///       steps:
///         - {do: reach, at: start + vec(0, 0, clearance), yaw: 0}
///         - {do: push, direction: vec(0, 1, 0), speed: speed, after_contact: stroke}
///         - {chain: withdraw, with: {height: 0.1}}   # another chain, parameters overridden
///
/// Expressions see: `target` (request target), `hand` (the acting hand's position when the step
/// starts), `start_hand` (when the action started), `head` (head camera position), `side`
/// (+1 left arm, -1 right arm), `pi`, the request's extra points, the parameters of the chain
/// and of the chains it includes (the outer chain's defaults win), and the `let` values.
///
/// Elementary steps and their arguments (expression arguments unless marked word):
///   speak    text (word; "{label}" is replaced by the request's label, "the object" if none)
///   look     at, duration, wait (word: yes|no, default no: the head turns while the next
///            steps run)
///   open     aperture (0 closed .. 1 open, default 1), duration
///   grasp    duration, settle; type (word: pinch) — closes the hand and judges the grasp from
///            the pads' touch and the fingers' aperture; the grasp_failed reflex if nothing held
///   release  duration — opens the hand; the hand no longer holds
///   reach    at; orientation (word: top_down | keep | toward, default top_down); yaw (top_down:
///            closing-axis yaw, default the parameter `yaw` or 0; tilt: lean of the fingers from
///            straight down, default the first reachable of ExecutorConfig::top_down_tilts_rad);
///            toward, roll (toward: the open side of the grip faces that point); constraint (word: closing_axis | pose; default
///            pose); duration, or speed (m/s) for a
///            duration from the distance; path (word: line — a straight Cartesian line, the
///            default — or joint: straight in joint space to the reach check's posture, for
///            transport motions); best_effort (word: yes — a target slightly out of reach is
///            replaced by the closest reachable pose, e.g. lifting near the body); until (word: contact — the step ends on contact
///            instead of firing the reflex); guard (word: none to disable the reflexes)
///   push     direction, speed (m/s), after_contact (m the hand travels after first contact),
///            max_travel (m without contact before giving up), contact_force (N of resistance
///            meaning contact), ramp (s of acceleration and deceleration)
///   home     duration — the arm, torso and head back to the rest posture (joint space)
///   wait     duration
///   stop     — the arm stops where it is (for reflex chains)
///
/// Reflex chains, run when a reflex fires (with reflexes disabled): reflex_contact,
/// reflex_object_lost, reflex_out_of_reach, reflex_grasp_failed.

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "macsi/action/expression.h"

namespace macsi::action {

struct StepSpec {
  std::string kind;   ///< elementary step (`do:`), empty for an included chain
  std::string chain;  ///< included chain (`chain:`)
  std::map<std::string, Expression> args;   ///< expression arguments (and `with:` overrides)
  std::map<std::string, std::string> words;  ///< word arguments
  std::string context;                       ///< where it was defined, for messages
};

struct ChainSpec {
  std::string name;
  std::string doc;
  std::vector<std::pair<std::string, Expression>> params;  ///< defaults, in order
  std::vector<std::pair<std::string, Expression>> let;     ///< derived values, in order
  Expression arm_y;                                        ///< empty: target.y
  std::vector<StepSpec> steps;
  std::string context;
};

/// The YAML text of the built-in chains.
const char* DefaultChainsYaml();

class ChainLibrary {
 public:
  /// The built-in chains (DefaultChainsYaml()).
  static ChainLibrary Builtin();
  /// Parses chains; throws macsi::Error naming the context, chain, step and key.
  static ChainLibrary FromYaml(const std::string& text, const std::string& context);
  static ChainLibrary FromYamlFile(const std::filesystem::path& path);

  /// Adds or replaces chains by name; the result is validated.
  void Merge(const ChainLibrary& other);
  /// Every included chain exists, no chain includes itself, the step kinds and arguments are
  /// known; throws macsi::Error otherwise.
  void Validate() const;

  bool Has(const std::string& name) const { return chains_.count(name) > 0; }
  /// Throws macsi::Error naming the unknown chain and listing the known ones.
  const ChainSpec& Get(const std::string& name) const;
  std::vector<std::string> names() const;

  /// The default parameters of a chain and every chain it includes (the outer chain's wins),
  /// in first-seen order.
  std::vector<std::pair<std::string, Expression>> AllParams(const std::string& name) const;

 private:
  std::map<std::string, ChainSpec> chains_;
};

}  // namespace macsi::action
