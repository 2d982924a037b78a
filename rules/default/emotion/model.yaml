kind: emotion-model
version: 1
description: >
  Danny, the emotional robot of paper 001 §3: state s = [friend, foe, absorbed], updated with
  s_i <- s_i + w * f_i and L1-normalised every step; Figure 1's levels, faces, motions and score.
models:
  default:
    description: The paper's robot with its low-variance desired behaviour.
    tree: low-variance
    w: 0.05            # the low-pass constant of §3.1 (the paper gives no value)
    rate: 10.0         # steps per second (the web cam's 10 fps, §4.1)
    dwell: 3           # a level is expressed for at least 3 steps (§3.1)
    rate_limit: 1      # the level changes by at most one degree per step (§3.1)
    while_absorbed: neutral  # "in this self-absorbed state, it takes on the neutral expression"
    initial: {friend: 0.25, foe: 0.25, absorbed: 0.5}
    absorbed:
      # a slow rise for a third of the period, then a fast fall for the two thirds (§3.1)
      period: 30.0       # seconds
      rise_time: 10.0    # seconds: one third of the period
      rise: 0.1          # per second: peaks at 1.0 after 10 s
      fall: 0.2          # per second: exponential rate (0.2/s = twice the rise at first)
      fall_shape: exponential  # `linear`: falls at `fall` per second, then rests at 0
      phase: 0.0         # fraction of a period at t = 0
      active_above: 0.4  # self-absorbed (neutral) while s_absorbed > 0.4; docs/emotion.md
    levels:
      - {level: 3, above: 0.80, face: beaming, motion: approach-3, steps: 3, score: 3}
      - {level: 2, above: 0.65, face: smiling, motion: approach-2, steps: 2, score: 2}
      - {level: 1, above: 0.55, face: content, motion: approach-1, steps: 1, score: 1}
      - {level: 0, face: neutral, motion: none, steps: 0, score: 0}
      - {level: -1, above: 0.55, face: wary, motion: withdraw-1, steps: -1, score: 0}
      - {level: -2, above: 0.65, face: frowning, motion: withdraw-2, steps: -2, score: 0}
      - {level: -3, above: 0.80, face: scowling, motion: withdraw-3, steps: -3, score: 0}

# The feature vocabulary (paper 001 §3.2, as the device layer reports it): what each input a
# decision tree may read can be. Checked on every step, for every tree of the rule set; a
# value outside it is an error, never a silent input. `number`: a real number (true/false is
# refused); `flag`: true/false or a number in [0, 1]. A missing or null feature takes the
# tree's default (see trees.yaml) or is an error.
features:
  # visual (one record per camera frame)
  screen_motion: {type: number, min: 0.0, max: 1.0, description: "fraction of pixels that changed"}
  brightness: {type: number, min: 0.0, max: 1.0, description: "mean grey level"}
  face_region_motion: {type: number, min: 0.0, max: 1.0, description: "fraction of face pixels that changed"}
  face_brightness: {type: number, min: 0.0, max: 1.0, description: "mean grey level of the face"}
  facing: {type: flag, description: "a face looks at the robot"}
  face_x: {type: number, min: 0.0, max: 1.0, description: "face centre, fraction of the width"}
  face_y: {type: number, min: 0.0, max: 1.0, description: "face centre, fraction of the height"}
  face_size: {type: number, min: 0.0, max: 1.0, description: "face width, fraction of the width"}
  face_motion: {type: number, min: 0.0, description: "face displacement since the last frame (px)"}
  face_jitter: {type: flag}
  face_continuous_motion: {type: flag}
  face_no_motion: {type: flag}
  face_motion_variance: {type: number, min: 0.0, description: "M: a variance, over 7 steps"}
  # audio (over the last second)
  bpm: {type: number, min: 0.0, description: "tempo in beats per minute"}
  bpm_confidence: {type: number, min: 0.0, max: 1.0}
  pitch: {type: number, min: 0.0, description: "this step's pitch (Hz)"}
  pitch_mean: {type: number, min: 0.0, description: "average pitch (Hz)"}
  pitch_mode: {type: number, min: 0.0, description: "mode pitch (Hz)"}
  pitch_variance: {type: number, min: 0.0, description: "P: a variance (Hz²)"}
  pitch_variance_cents: {type: number, min: 0.0, description: "a variance (cents²)"}
