# NAO V5 (H25) for gestureflow's Bullet backend (NaoBullet), written from the public figures in docs/nao.md:
# masses, joint offsets, joint limits, torque and speed limits. Not a copy of any URDF; no meshes.
#
# Frames: x forward, y left, z up; every joint frame is parallel to the torso frame when all angles are 0
# (arms then point forward, legs straight down). `at` is the joint's position in its parent's joint frame.
# Each link is a uniform solid of its collider: its centre of mass is the collider's centre (`shape.at`, in the
# link's joint frame) and its diagonal inertia is that solid's (a principal frame, as btMultiBody wants).
# Links that should touch nothing have a small sphere with `collide: false` (a motor is only solved when its
# link or its parent has a collider — docs/nao.md). `motor` names the actuator: LHipYawPitch and RHipYawPitch
# share ONE motor, as on the real robot. Torque (N m) and speed (rad/s) limits of the legs are the documented
# ones; those of the head, arms and hands are estimates (they carry no weight in any motion).
name: nao_v5
links:
  - {name: torso, mass: 1.04956, shape: {box: [0.090, 0.110, 0.160], at: [-0.010, 0, 0.035]}}

  - {name: Neck, parent: torso, mass: 0.07842, shape: {sphere: 0.005, collide: false},
     joint: {name: HeadYaw, at: [0, 0, 0.1265], axis: [0, 0, 1], limits: [-2.0857, 2.0857], effort: 1.5, velocity: 8.27}}
  - {name: Head, parent: Neck, mass: 0.60533, shape: {box: [0.110, 0.130, 0.115], at: [0, 0, 0.055]},
     joint: {name: HeadPitch, at: [0, 0, 0], axis: [0, 1, 0], limits: [-0.672, 0.515], effort: 1.5, velocity: 7.19}}

  - {name: LShoulder, parent: torso, mass: 0.09304, shape: {sphere: 0.005, collide: false},
     joint: {name: LShoulderPitch, at: [0, 0.098, 0.100], axis: [0, 1, 0], limits: [-2.0857, 2.0857], effort: 1.3, velocity: 8.27}}
  - {name: LBicep, parent: LShoulder, mass: 0.15777, shape: {capsule: [0.022, 0.060], axis: x, at: [0.052, 0, 0]},
     joint: {name: LShoulderRoll, at: [0, 0, 0], axis: [0, 0, 1], limits: [-0.314, 1.326], effort: 1.3, velocity: 7.19}}
  - {name: LElbow, parent: LBicep, mass: 0.06483, shape: {sphere: 0.005, collide: false},
     joint: {name: LElbowYaw, at: [0.105, 0, 0], axis: [1, 0, 0], limits: [-2.0857, 2.0857], effort: 1.3, velocity: 8.27}}
  - {name: LForeArm, parent: LElbow, mass: 0.07761, shape: {capsule: [0.020, 0.020], axis: x, at: [0.028, 0, 0]},
     joint: {name: LElbowRoll, at: [0, 0, 0], axis: [0, 0, 1], limits: [-1.5446, -0.0349], effort: 1.3, velocity: 7.19}}
  - {name: LWrist, parent: LForeArm, mass: 0.15533, shape: {capsule: [0.020, 0.025], axis: x, at: [0.035, 0, 0]},
     joint: {name: LWristYaw, at: [0.05595, 0, 0], axis: [1, 0, 0], limits: [-1.8239, 1.8239], effort: 0.4, velocity: 24.6}}
  - {name: LHand, parent: LWrist, mass: 0.03000, shape: {sphere: 0.015, at: [0.005, 0, 0]},
     joint: {name: LHand, at: [0.05775, 0, 0], axis: [1, 0, 0], limits: [0, 1], effort: 0.3, velocity: 8.3}}

  - {name: RShoulder, parent: torso, mass: 0.09304, shape: {sphere: 0.005, collide: false},
     joint: {name: RShoulderPitch, at: [0, -0.098, 0.100], axis: [0, 1, 0], limits: [-2.0857, 2.0857], effort: 1.3, velocity: 8.27}}
  - {name: RBicep, parent: RShoulder, mass: 0.15777, shape: {capsule: [0.022, 0.060], axis: x, at: [0.052, 0, 0]},
     joint: {name: RShoulderRoll, at: [0, 0, 0], axis: [0, 0, 1], limits: [-1.326, 0.314], effort: 1.3, velocity: 7.19}}
  - {name: RElbow, parent: RBicep, mass: 0.06483, shape: {sphere: 0.005, collide: false},
     joint: {name: RElbowYaw, at: [0.105, 0, 0], axis: [1, 0, 0], limits: [-2.0857, 2.0857], effort: 1.3, velocity: 8.27}}
  - {name: RForeArm, parent: RElbow, mass: 0.07761, shape: {capsule: [0.020, 0.020], axis: x, at: [0.028, 0, 0]},
     joint: {name: RElbowRoll, at: [0, 0, 0], axis: [0, 0, 1], limits: [0.0349, 1.5446], effort: 1.3, velocity: 7.19}}
  - {name: RWrist, parent: RForeArm, mass: 0.15533, shape: {capsule: [0.020, 0.025], axis: x, at: [0.035, 0, 0]},
     joint: {name: RWristYaw, at: [0.05595, 0, 0], axis: [1, 0, 0], limits: [-1.8239, 1.8239], effort: 0.4, velocity: 24.6}}
  - {name: RHand, parent: RWrist, mass: 0.03000, shape: {sphere: 0.015, at: [0.005, 0, 0]},
     joint: {name: RHand, at: [0.05775, 0, 0], axis: [1, 0, 0], limits: [0, 1], effort: 0.3, velocity: 8.3}}

  - {name: LPelvis, parent: torso, mass: 0.06981, shape: {sphere: 0.005, collide: false},
     joint: {name: LHipYawPitch, at: [0, 0.050, -0.085], axis: [0, 0.70710678, -0.70710678], limits: [-1.1453, 0.7407],
             effort: 3.2, velocity: 4.16, motor: HipYawPitch}}
  - {name: LHip, parent: LPelvis, mass: 0.14053, shape: {box: [0.050, 0.040, 0.040], at: [0, 0, -0.005]},
     joint: {name: LHipRoll, at: [0, 0, 0], axis: [1, 0, 0], limits: [-0.3794, 0.7905], effort: 3.35, velocity: 4.16}}
  - {name: LThigh, parent: LHip, mass: 0.38968, shape: {capsule: [0.028, 0.044], axis: z, at: [0, 0, -0.050]},
     joint: {name: LHipPitch, at: [0, 0, 0], axis: [0, 1, 0], limits: [-1.5359, 0.4840], effort: 3.02, velocity: 6.40}}
  - {name: LTibia, parent: LThigh, mass: 0.30142, shape: {capsule: [0.025, 0.053], axis: z, at: [0, 0, -0.0515]},
     joint: {name: LKneePitch, at: [0, 0, -0.100], axis: [0, 1, 0], limits: [-0.0923, 2.1126], effort: 3.02, velocity: 6.40}}
  - {name: LAnklePitch, parent: LTibia, mass: 0.13416, shape: {sphere: 0.005, collide: false},
     joint: {name: LAnklePitch, at: [0, 0, -0.1029], axis: [0, 1, 0], limits: [-1.1894, 0.9226], effort: 3.02, velocity: 6.40}}
  - {name: LFoot, parent: LAnklePitch, mass: 0.17184, shape: {box: [0.160, 0.060, 0.020], at: [0.0225, 0, -0.03511]},
     joint: {name: LAnkleRoll, at: [0, 0, 0], axis: [1, 0, 0], limits: [-0.3978, 0.7690], effort: 3.35, velocity: 4.16}}

  - {name: RPelvis, parent: torso, mass: 0.06981, shape: {sphere: 0.005, collide: false},
     joint: {name: RHipYawPitch, at: [0, -0.050, -0.085], axis: [0, 0.70710678, 0.70710678], limits: [-1.1453, 0.7407],
             effort: 3.2, velocity: 4.16, motor: HipYawPitch}}
  - {name: RHip, parent: RPelvis, mass: 0.14053, shape: {box: [0.050, 0.040, 0.040], at: [0, 0, -0.005]},
     joint: {name: RHipRoll, at: [0, 0, 0], axis: [1, 0, 0], limits: [-0.7905, 0.3794], effort: 3.35, velocity: 4.16}}
  - {name: RThigh, parent: RHip, mass: 0.38968, shape: {capsule: [0.028, 0.044], axis: z, at: [0, 0, -0.050]},
     joint: {name: RHipPitch, at: [0, 0, 0], axis: [0, 1, 0], limits: [-1.5359, 0.4840], effort: 3.02, velocity: 6.40}}
  - {name: RTibia, parent: RThigh, mass: 0.30142, shape: {capsule: [0.025, 0.053], axis: z, at: [0, 0, -0.0515]},
     joint: {name: RKneePitch, at: [0, 0, -0.100], axis: [0, 1, 0], limits: [-0.0923, 2.1126], effort: 3.02, velocity: 6.40}}
  - {name: RAnklePitch, parent: RTibia, mass: 0.13416, shape: {sphere: 0.005, collide: false},
     joint: {name: RAnklePitch, at: [0, 0, -0.1029], axis: [0, 1, 0], limits: [-1.1863, 0.9320], effort: 3.02, velocity: 6.40}}
  - {name: RFoot, parent: RAnklePitch, mass: 0.17184, shape: {box: [0.160, 0.060, 0.020], at: [0.0225, 0, -0.03511]},
     joint: {name: RAnkleRoll, at: [0, 0, 0], axis: [1, 0, 0], limits: [-0.7690, 0.3978], effort: 3.35, velocity: 4.16}}

# Named postures (joint -> rad; joints not named are 0 or the limit nearest 0; Hip/Knee/Ankle apply to both legs, Shoulder... to both arms
# with the right side's roll mirrored). `stand` is the crouched stance of NAO motions.
postures:
  stand: {HipPitch: -0.525, KneePitch: 1.05, AnklePitch: -0.525, ShoulderPitch: 1.45, ShoulderRoll: 0.15,
          ElbowYaw: -1.2, ElbowRoll: -0.5}
  # sit_down ends in `sit`, a crouched rest on the feet with the hands on the knees (docs/nao.md says why the
  # seat does not reach the ground with these joint limits); stand_up rises through `squat` to `stand`.
  squat: {HipPitch: -1.1, KneePitch: 2.0, AnklePitch: -1.0, ShoulderPitch: 0.6, ShoulderRoll: 0.15, ElbowYaw: -1.2, ElbowRoll: -0.5}
  sit: {HipPitch: -1.2, KneePitch: 2.1, AnklePitch: -1.05, ShoulderPitch: 0.9, ShoulderRoll: 0.1, ElbowYaw: -1.4, ElbowRoll: -0.3}

# Keyframe motions: [posture, seconds to reach it from the previous one], eased. `seat:` would list the links
# allowed to touch the ground while sitting down, sitting and standing up (for a sit that rests on the ground);
# the crouched sit needs none, so every link but the feet touching the ground is a fall.
keyframes:
  sit_down: [[squat, 1.6], [sit, 1.0]]
  stand_up: [[squat, 1.0], [stand, 1.6]]
