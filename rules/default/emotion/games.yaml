kind: emotion-game
version: 1
description: >
  The games of paper 001 §1 and §4 and the four desired behaviours of §4.2, each with a
  simulated participant who aims at the middle (geometric mean) of the behaviour's bands with
  the same skill (log-normal spread), so behaviours can be compared in simulation.
games:
  one-player:
    description: The robot starts 150 units (3 m) away and moves by its motion output; one minute.
    players: 1
    model: default
    seconds: 60
    start: 150    # motion units between robot and player at the start (3 m)
    far: 300      # the robot never withdraws beyond this (6 m)
    unit: 0.02    # metres per motion unit
  tug-of-war:
    description: >
      Two players 300 units (6 m) apart, the robot midway, a friend and a foe value toward each
      player and one self-absorbed value, in one state vector. Each step the
      robot moves by the difference of its two motion outputs (net pull); reaching a player wins,
      otherwise the closer player wins when the minute is up (a draw exactly in the middle).
    players: 2
    model: default
    seconds: 60
    reach: 150    # units from the middle to each player (3 m)
    pull: net
    at_timeout: closer
    absorbed: shared  # one self-absorbed value for the robot ("the robot has other needs")
    unit: 0.02
behaviours:
  low:
    description: low variance (Figure 2)
    tree: low-variance
    participant: {pitch_variance: 31.6, motion_variance: 0.548, facing: 0.95, spread: 0.35, persistence: 0.8}
  medium:
    description: medium variance (Figure 2)
    tree: medium-variance
    participant: {pitch_variance: 6325.0, motion_variance: 2.29, facing: 0.95, spread: 0.35, persistence: 0.8}
  high:
    description: high variance as printed (Figure 2)
    tree: high-variance
    participant: {pitch_variance: 20000.0, motion_variance: 5.92, facing: 0.95, spread: 0.35, persistence: 0.8}
  either:
    description: either pitch or motion (Figure 3)
    tree: either
    participant: {pitch_variance: 31.6, motion_variance: 0.548, facing: 0.95, spread: 0.35, persistence: 0.8}
