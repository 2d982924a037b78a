kind: emotion-participants
version: 1
description: >
  Simulated participants who learn what the robot likes (a rehearsal of paper 001 §4.2, not a
  model of real people). Each starts from a natural behaviour drawn from the prior, holds an aim
  for an episode, judges it by what the feedback condition shows, keeps a better aim and drops a
  worse one. See docs/emotion.md for what these numbers predict and how sensitive that is.
learners:
  default:
    description: Speech-like natural behaviour; the face is clearer than motion, the score exact but blind to dislike.
    prior:
      pitch_variance: {median: 300.0, spread: 1.0}   # Hz², log-normal (regular speech)
      motion_variance: {median: 0.8, spread: 0.6}    # face motion variance over 7 steps
      facing: 0.95                                   # share of steps facing the robot
    jitter: 0.35        # log spread of the behaviour around the aim (as the aiming participants)
    persistence: 0.8    # step-to-step correlation of that spread
    episode: 3.0        # seconds per try (30 steps)
    step: 0.6           # log size of a new try
    forget: 0.3         # the remembered worth of the aim fades 30% towards each worse try
    channels:           # how a person reads each channel: weight and noise per step (in levels)
      motion: {weight: 1.0, noise: 2.0}   # approach/withdraw: seen, but hard to grade
      face: {weight: 1.0, noise: 0.5}     # the face: graded, immediate
      score: {weight: 1.0, noise: 0.2}    # the score: exact, but 0 for neutral and foe alike
    conditions:         # the paper's four feedback conditions (§4.2)
      motion: [motion]
      motion+face: [motion, face]
      motion+score: [motion, score]
      motion+face+score: [motion, face, score]
