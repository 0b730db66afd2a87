# IsaacLab's Isaac-Velocity-Flat-Anymal-C-v0 "policy" observation group, in its order (48 values).
# No term is scaled or clipped; training noise is not applied at evaluation.
# Joint terms follow the checkpoint joint order (the policy file's joint_order).
name: isaaclab_velocity_flat_48
description: base velocity tracking, blind (IsaacLab velocity_env_cfg.py PolicyCfg without height_scan)
terms:
  - {name: base_lin_vel, size: 3}        # COM linear velocity, base frame
  - {name: base_ang_vel, size: 3}        # base frame
  - {name: projected_gravity, size: 3}   # unit gravity in the base frame, upright (0, 0, -1)
  - {name: velocity_commands, size: 3}   # (vx, vy, wz)
  - {name: joint_pos_rel, size: 12}      # q - q_default
  - {name: joint_vel, size: 12}          # qd
  - {name: last_action, size: 12}        # previous raw action, zeros at reset
