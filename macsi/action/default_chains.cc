// The built-in action chains: the paper's elementary and complex actions (§II-C) as data.
#include "macsi/action/chain.h"

namespace macsi::action {

const char* DefaultChainsYaml() {
  return R"yaml(
chains:
  # ---------------- elementary actions ----------------
  - name: speak
    doc: say the request's text
    steps:
      - {do: speak, text: "{text}"}
  - name: look
    doc: turn the head to fixate the target
    params: {duration: 0.5}
    steps:
      - {do: look, at: target, duration: duration, wait: "yes"}
  - name: reach
    doc: move the hand to the target, fingers down, pads closing along the yaw direction
    params: {yaw: 0, speed: 0.35}
    steps:
      - {do: reach, at: target, yaw: yaw, speed: speed}
  - name: grasp
    doc: close the hand where it is and judge the grasp by touch and aperture
    steps:
      - {do: grasp, type: pinch}
  - name: release
    doc: open the hand
    steps:
      - {do: release}
  - name: home
    doc: arm, torso and head back to the rest posture
    steps:
      - {do: home}

  # ---------------- building blocks ----------------
  - name: pick
    doc: >-
      open, reach above the grasp point, descend (stopping early where the fingers touch
      something, e.g. a wide base), close (take without speech)
    params:
      approach_height: 0.10  # m of the approach above the grasp point, at least
      object_top: 1.5 * target.z  # m, the object's top (perception may give it; this guess
                                  # from the visible-surface centroid errs on the high side)
      top_clearance: 0.05    # m between the object's top and the grasp point when approaching
      grasp_fraction: 0.6    # grasp height / target height (the target: a visible-surface centroid)
      grasp_min_z: 0.055     # m: the pads' lower edges stay about 1 cm above the table
      yaw: 0                 # rad, direction of the pads' closing axis from the robot's y
    let:
      - grasp_point: "vec(target.x, target.y, max(grasp_fraction * target.z, grasp_min_z))"
    steps:
      - {do: open, aperture: 1, duration: 0.3}
      - {do: reach, at: "vec(grasp_point.x, grasp_point.y, max(grasp_point.z + approach_height, object_top + top_clearance))", yaw: yaw, best_effort: "yes"}
      - {do: reach, at: grasp_point, yaw: yaw, speed: 0.2, until: contact}
      - {do: grasp, type: pinch}
  - name: lift_hand
    doc: >-
      raise the hand: first straight up with its orientation held (off the table), then as far
      as the arm goes up to `height`, turning about the closing axis if the arm needs it
    params: {height: 0.15}
    steps:
      - {do: reach, at: "hand + vec(0, 0, 0.03)", orientation: keep, speed: 0.15}
      - {do: reach, at: "hand + vec(0, 0, height - 0.03)", orientation: keep, constraint: closing_axis, speed: 0.25, best_effort: "yes"}
  - name: withdraw
    doc: raise the hand keeping its orientation, then go back to the rest posture
    params: {clearance: 0.10}
    steps:
      - {do: reach, at: "hand + vec(0, 0, clearance)", orientation: keep, constraint: closing_axis, speed: 0.3, best_effort: "yes"}
      - {do: home}
  - name: withdraw_open
    doc: >-
      after letting go: raise the open hand straight up (fingers down, the arm choosing the
      lean) by `clearance` and at least to `safe_z`, then go back to the rest posture
    params: {clearance: 0.10, safe_z: 0.2}
    steps:
      - {do: reach, at: "vec(hand.x, hand.y, max(hand.z + clearance, safe_z))", speed: 0.3, best_effort: "yes"}
      - {do: home}

  # ---------------- complex actions ----------------
  - name: take
    doc: reach and grasp; the hand keeps holding
    steps:
      - {do: speak, text: "Now I take the {label}"}
      - {do: look, at: target}
      - {chain: pick}
  - name: lift
    doc: upward movement of the holding hand
    steps:
      - {chain: lift_hand}
  - name: throw
    doc: >-
      take, lift, move the hand `release_forward` away from the body while turning it about its
      closing axis by `release_tilt` (the object turns with it, so it lands on another side),
      release over the table, withdraw
    params:
      drop_height: 0.15     # m the hand rises above the grasp point
      release_tilt: 0       # rad the hand turns about its closing axis before letting go
      release_forward: 0    # m the hand moves along the robot's x before letting go
    steps:
      - {do: speak, text: "Now I throw the {label}"}
      - {do: look, at: target}
      - {chain: pick}
      - {chain: lift_hand, with: {height: drop_height}}
      - {do: reach, at: "hand + vec(release_forward, 0, 0)", yaw: yaw, tilt: release_tilt, duration: 0.5, best_effort: "yes"}
      - {do: release, duration: 0.15}
      - {do: wait, duration: 0.3}
      - {chain: withdraw_open}
  - name: push_left
    doc: >-
      reach beside the object on its right, lower the closed hand, move it along +y at a fixed
      speed until it has travelled `stroke` after first contact, withdraw
    params:
      gap: 0.13            # m from the target to the hand's start along -y
      push_height: 0.045   # m, height of the grasp point during the stroke
      tilt: 1.57           # rad: the fingers point forward, the closed hand a vertical paddle
      clearance: 0.10      # m above the start for the approach
      stroke: 0.08         # m the hand travels after first contact
      speed: 0.25          # m/s of the stroke
      max_travel: 0.25     # m without contact before giving up
      contact_force: 0.4   # N of resistance meaning contact
      ramp: 0.08           # s to reach the stroke's speed and to brake from it
    arm_y: "target.y - 0.02"
    let:
      - start: "vec(target.x, target.y - gap, push_height)"
    steps:
      - {do: speak, text: "Now I push the {label}"}
      - {do: look, at: target}
      - {do: open, aperture: 0, duration: 0.3}
      - {do: reach, at: "start + vec(0, 0, clearance)", yaw: 0, tilt: tilt, path: joint}
      - {do: reach, at: start, yaw: 0, tilt: tilt, speed: 0.2}
      - {do: push, direction: "vec(0, 1, 0)", speed: speed, after_contact: stroke, max_travel: max_travel, contact_force: contact_force, ramp: ramp}
      - {chain: withdraw}
  - name: push_right
    doc: the mirror of push_left, along -y
    params:
      gap: 0.13
      push_height: 0.045
      tilt: 1.57
      clearance: 0.10
      stroke: 0.08
      speed: 0.25
      max_travel: 0.25
      contact_force: 0.4
      ramp: 0.08
    arm_y: "target.y + 0.02"
    let:
      - start: "vec(target.x, target.y + gap, push_height)"
    steps:
      - {do: speak, text: "Now I push the {label}"}
      - {do: look, at: target}
      - {do: open, aperture: 0, duration: 0.3}
      - {do: reach, at: "start + vec(0, 0, clearance)", yaw: 0, tilt: tilt, path: joint}
      - {do: reach, at: start, yaw: 0, tilt: tilt, speed: 0.2}
      - {do: push, direction: "vec(0, -1, 0)", speed: speed, after_contact: stroke, max_travel: max_travel, contact_force: contact_force, ramp: ramp}
      - {chain: withdraw}
  - name: rotate
    doc: take, lift, lower it back turned about the vertical by `angle`, release, withdraw
    params: {angle: 1.2, rotate_lift: 0.05}
    steps:
      - {do: speak, text: "Now I turn the {label}"}
      - {do: look, at: target}
      - {chain: pick}
      - {chain: lift_hand, with: {height: rotate_lift}}
      - {do: reach, at: "grasp_point + vec(0, 0, 0.005)", yaw: "yaw + angle", speed: 0.15, until: contact}
      - {do: release}
      - {chain: withdraw_open}
  - name: put_on
    doc: take, lift, carry above the point `place`, lower it from the top until contact, release, withdraw
    params: {carry_height: 0.15}
    steps:
      - {do: speak, text: "Now I put the {label} there"}
      - {do: look, at: target}
      - {chain: pick}
      - {chain: lift_hand, with: {height: carry_height}}
      - {do: look, at: place}
      - {do: reach, at: "vec(place.x, place.y, hand.z)", yaw: yaw, path: joint}
      - {do: reach, at: "vec(place.x, place.y, place.z + grasp_point.z - 0.01)", yaw: yaw, speed: 0.12, until: contact}
      - {do: release}
      - {chain: withdraw_open}
  - name: observe
    doc: >-
      take, lift, bring the hand before the head camera, look at it and turn it about the
      vertical both ways so that the object between the pads shows its sides to the camera
      through the open side of the grip, put it back where it was, withdraw
    params: {show_x: 0.32, show_z: 0.20, show_turn: 0.7}
    let:
      - show_point: "vec(show_x, 0.5 * target.y, show_z)"
    steps:
      - {do: speak, text: "Let me look at the {label}"}
      - {do: look, at: target}
      - {chain: pick}
      - {chain: lift_hand, with: {height: 0.1}}
      - {do: reach, at: show_point, yaw: yaw, speed: 0.25, best_effort: "yes"}
      - {do: look, at: show_point, wait: "yes"}
      - {do: reach, at: hand, yaw: "yaw + show_turn", duration: 0.8, best_effort: "yes"}
      - {do: reach, at: hand, yaw: "yaw - show_turn", duration: 1.2, best_effort: "yes"}
      - {do: reach, at: "grasp_point + vec(0, 0, 0.1)", yaw: yaw, speed: 0.25, best_effort: "yes"}
      - {do: reach, at: "grasp_point + vec(0, 0, 0.005)", yaw: yaw, speed: 0.12, until: contact}
      - {do: release}
      - {chain: withdraw_open}
  - name: give
    doc: take, lift, reach towards the caregiver across the table, release, withdraw
    params: {give_x: 0.46, give_z: 0.2}
    steps:
      - {do: speak, text: "Here is the {label}"}
      - {do: look, at: target}
      - {chain: pick}
      - {chain: lift_hand, with: {height: 0.1}}
      - {do: reach, at: "vec(give_x, 0.5 * target.y, give_z)", yaw: yaw, speed: 0.25}
      - {do: release}
      - {do: wait, duration: 0.5}
      - {chain: withdraw_open}

  # ---------------- reflexes (run with reflexes disabled) ----------------
  - name: reflex_contact
    doc: stop, back off upwards, let go of anything held, rest
    steps:
      - {do: stop}
      - {do: reach, at: "hand + vec(0, 0, 0.05)", orientation: keep, constraint: closing_axis, duration: 0.5, best_effort: "yes"}
      - {do: release, duration: 0.2}
      - {do: home}
  - name: reflex_object_lost
    doc: stop, open the hand, back off upwards, rest
    steps:
      - {do: stop}
      - {do: open, aperture: 1, duration: 0.2}
      - {do: reach, at: "hand + vec(0, 0, 0.05)", orientation: keep, constraint: closing_axis, duration: 0.5, best_effort: "yes"}
      - {do: home}
  - name: reflex_grasp_failed
    doc: open the hand, back off upwards, rest
    steps:
      - {do: open, aperture: 1, duration: 0.2}
      - {do: reach, at: "hand + vec(0, 0, 0.08)", orientation: keep, constraint: closing_axis, duration: 0.6, best_effort: "yes"}
      - {do: home}
  - name: reflex_out_of_reach
    doc: stop, let go of anything held, rest
    steps:
      - {do: stop}
      - {do: release, duration: 0.2}
      - {do: home}
)yaml";
}

}  // namespace macsi::action
