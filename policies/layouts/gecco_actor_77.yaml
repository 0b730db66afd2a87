# The GeCCo actor observation (77 values) in the paper's order ("Observation and Action space").
# The paper fixes neither the order within the vector nor scales; a checkpoint trained otherwise
# needs its own layout file. Feet in robot.yaml order (xyz per foot); joints in checkpoint order.
name: gecco_actor_77
description: GeCCo contact-conditioned policy, actor observation
terms:
  - {name: base_lin_vel, size: 3}
  - {name: base_ang_vel, size: 3}
  - {name: projected_gravity, size: 3}
  - {name: foot_contact, size: 4}                 # 1 when the foot touches the terrain
  - {name: foot_pos_base, size: 12}               # foot positions relative to the base, base frame
  - {name: contact_command_error_base, size: 12}  # target centre minus foot, base frame
  - {name: contact_satisfied, size: 4}            # 1 when the foot satisfies its current target
  - {name: joint_pos_rel, size: 12}
  - {name: joint_vel, size: 12}
  - {name: last_action, size: 12}
