# IsaacLab's Isaac-Velocity-Rough-Anymal-C-v0 "policy" observation group (235 values): the flat 48
# followed by the height scan. Height scan (RayCasterCfg on the base, yaw-aligned, vertical rays
# from 20 m above the base, GridPatternCfg resolution 0.1 size [1.6, 1.0], x fastest):
# value = base_z - hit_z - 0.5 (the offset below), clipped to [-1, 1]; a miss reads -1.
name: isaaclab_velocity_rough_235
description: base velocity tracking with IsaacLab's 17 x 11 height scan
terms:
  - {name: base_lin_vel, size: 3}
  - {name: base_ang_vel, size: 3}
  - {name: projected_gravity, size: 3}
  - {name: velocity_commands, size: 3}
  - {name: joint_pos_rel, size: 12}
  - {name: joint_vel, size: 12}
  - {name: last_action, size: 12}
  - name: height_scan
    size: 187
    resolution: 0.1
    extent: [1.6, 1.0]
    ray_start_height: 20.0
    offset: 0.5
    clip: [-1.0, 1.0]
