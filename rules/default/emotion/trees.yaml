kind: decision-trees
version: 1
description: >
  The four desired behaviours of paper 001 §4.2 as decision trees (Figures 2 and 3). Inputs are
  the device layer's feature names: `facing` (bool or 0-1), `pitch_variance` (P, Hz², over the
  last second) and `face_motion_variance` (M, over 7 steps). Leaves emit f_friend and f_foe.
  Siblings are tried in the order written; the first band that holds wins. The paper prints
  strict bands (1.0 < P < 1000.0); we close each upper end (`le`) so that adjacent bands abut
  and no single value (1000.0, 1.5, 3.5) falls between them. Each variance tree lists the
  paper's three pitch classes as siblings, the desired class first, so the tree states the whole
  classification of Figure 2 and an overlap goes to the desired class. The paper's own medium
  (1000, 40000) and high (10000, 40000) pitch bands overlap; `empathy-rules check` says so
  (W701). Recordings report no pitch variance without voice and no face motion variance without
  a face (None); the defaults read those as 0. `facing` has no default: a record without it is an
  error. A player who does not face the robot is disliked (foe 1): "Facing the agent with which
  we communicate is an important feature of human communication" (§3.2); the earlier reading,
  no input at all ({friend: 0, foe: 0}), froze the state of a player who looked away. See
  docs/emotion.md.
trees:
  low-variance:
    description: "Figure 2, low thresholds: facing, 1.0 < P <= 1000.0 and 0.2 < M <= 1.5."
    defaults: {pitch_variance: 0.0, face_motion_variance: 0.0}  # no voice / no face seen
    root:
      feature: facing
      branches:
        - label: facing
          when: {ge: 0.5}
          then:
            feature: pitch_variance
            overlap: first-wins  # Figure 2 prints medium and high bands that overlap; first wins
            branches:
              - label: low pitch variance (desired)
                when: {gt: 1.0, le: 1000.0}
                then:
                  feature: face_motion_variance
                  branches:
                    - label: low motion variance
                      when: {gt: 0.2, le: 1.5}
                      then: {friend: 1.0, foe: 0.0}
                  else: {friend: 0.0, foe: 1.0}
              - label: medium pitch variance
                when: {gt: 1000.0, le: 40000.0}
                then: {friend: 0.0, foe: 1.0}
              - label: high pitch variance
                when: {gt: 10000.0, le: 40000.0}
                then: {friend: 0.0, foe: 1.0}
            else: {friend: 0.0, foe: 1.0, note: silent or yelling}
      else: {friend: 0.0, foe: 1.0, note: "turned away: counts against the player"}

  medium-variance:
    description: "Figure 2, medium thresholds: facing, 1000.0 < P <= 40000.0 and 1.5 < M <= 3.5."
    defaults: {pitch_variance: 0.0, face_motion_variance: 0.0}  # no voice / no face seen
    root:
      feature: facing
      branches:
        - label: facing
          when: {ge: 0.5}
          then:
            feature: pitch_variance
            overlap: first-wins  # Figure 2 prints medium and high bands that overlap; first wins
            branches:
              - label: medium pitch variance (desired)
                when: {gt: 1000.0, le: 40000.0}
                then:
                  feature: face_motion_variance
                  branches:
                    - label: medium motion variance
                      when: {gt: 1.5, le: 3.5}
                      then: {friend: 1.0, foe: 0.0}
                  else: {friend: 0.0, foe: 1.0}
              - label: low pitch variance
                when: {gt: 1.0, le: 1000.0}
                then: {friend: 0.0, foe: 1.0}
              - label: high pitch variance
                when: {gt: 10000.0, le: 40000.0}
                then: {friend: 0.0, foe: 1.0}
            else: {friend: 0.0, foe: 1.0, note: silent or yelling}
      else: {friend: 0.0, foe: 1.0, note: "turned away: counts against the player"}

  high-variance:
    description: "Figure 2, high thresholds as printed: facing, 10000.0 < P <= 40000.0 and 3.5 < M <= 10.0."
    defaults: {pitch_variance: 0.0, face_motion_variance: 0.0}  # no voice / no face seen
    root:
      feature: facing
      branches:
        - label: facing
          when: {ge: 0.5}
          then:
            feature: pitch_variance
            overlap: first-wins  # Figure 2 prints medium and high bands that overlap; first wins
            branches:
              - label: high pitch variance (desired)
                when: {gt: 10000.0, le: 40000.0}
                then:
                  feature: face_motion_variance
                  branches:
                    - label: high motion variance
                      when: {gt: 3.5, le: 10.0}
                      then: {friend: 1.0, foe: 0.0}
                  else: {friend: 0.0, foe: 1.0}
              - label: medium pitch variance
                when: {gt: 1000.0, le: 40000.0}
                then: {friend: 0.0, foe: 1.0}
              - label: low pitch variance
                when: {gt: 1.0, le: 1000.0}
                then: {friend: 0.0, foe: 1.0}
            else: {friend: 0.0, foe: 1.0, note: silent or yelling}
      else: {friend: 0.0, foe: 1.0, note: "turned away: counts against the player"}

  either:
    description: >
      Figure 3, "either pitch or motion": facing and either any pitch variation (P > 1.0, the
      floor of the low band) or any face motion (M > 0.2, likewise) pleases the robot.
    defaults: {pitch_variance: 0.0, face_motion_variance: 0.0}  # no voice / no face seen
    root:
      feature: facing
      branches:
        - label: facing
          when: {ge: 0.5}
          then:
            feature: pitch_variance
            branches:
              - label: speaking
                when: {gt: 1.0}
                then: {friend: 1.0, foe: 0.0}
            else:
              feature: face_motion_variance
              branches:
                - label: moving
                  when: {gt: 0.2}
                  then: {friend: 1.0, foe: 0.0}
              else: {friend: 0.0, foe: 1.0, note: neither speaking nor moving}
      else: {friend: 0.0, foe: 1.0, note: "turned away: counts against the player"}
