# contact-ref with the reach placement (kind contact_ref_stairs; experimental, not the suites'
# default): contact_ref's controller (policies/contact_ref.yaml; its parameters but for those below) where the targets'
# heights spread more than 0.15 m and the usual body placement leaves a leg out of reach, places
# the body for the legs' reach instead (pitch up to 0.7 rad nose up and 0.5 rad nose down, height,
# a fore-aft shift), leaves out the learnt landing aim and lets step-down swings finish their
# travel before they descend. The usual placement may pitch 0.7 rad nose up (0.35 nose down, as
# contact_ref), swings onto a higher foothold bulge 0.1 m outwards (the abduction joints otherwise
# sat at their limit on the higher flights), and a pair lifts off after 0.5 s of double support at
# the latest. It climbs the 0.10 and 0.15 m flights of bench/stairs_sweep.yaml, which contact_ref
# does not; it fails on the paper's 0.20 m flights and on the way down from 0.15 m. It is not the
# default because it costs the paper suite elsewhere (README, "The riser sweep").
name: contact_ref_stairs
kind: contact_ref_stairs
layout: layouts/gecco_actor_77.yaml
command: contact_plan
action:
  scale: 0.5
  offset: default_pose
joint_order: [LF_HAA, LH_HAA, RF_HAA, RH_HAA, LF_HFE, LH_HFE, RF_HFE, RH_HFE,
              LF_KFE, LH_KFE, RF_KFE, RH_KFE]
actuator:
  type: pd
  kp: 150.0
  kd: 4.0
  effort_limit: 80.0
# contact_ref's parameters that differ for the flights (the reach placement, the step-down travel
# and the step-up bulge are the kind's own: ContactRefStairsController in contact_ref.hpp).
params:
  max_pitch_up: 0.7
  shift_timeout: 0.5
  push_gain: 3.0
  max_push: 0.2
