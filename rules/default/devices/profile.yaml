kind: device-profile
version: 1
description: >
  The devices of the papers' robots: the six pressure sensors of the paper-000 stuffed-animal
  robot (paper 000 §2.2, Figure 2) and the microphone and webcam of paper 001 (§3.2, §4.1).
profiles:
  default:
    description: Paper 000's touch robot with paper 001's microphone and webcam.
    step_rate: 10.0              # engine steps per second (paper 001 runs at the camera's 10 fps)
    touch:
      description: >
        Threshold processing of raw pressure (paper 000 §2.2: "detects touch positions by
        threshold processing"). Pressures are in sensor units; thresholds are above baseline.
      sample_rate: 100.0         # samples per second per sensor
      touch_threshold: 0.25      # above baseline: a contact starts ...
      release_threshold: 0.12    # ... and ends below this (hysteresis)
      debounce: 3                # samples an edge must hold (30 ms)
      baseline:
        time_constant: 1.0       # seconds; the level follows the rest samples this slowly
        update_every: 100        # samples between baseline updates (1 s)
        init_samples: 5          # the median of the first samples starts the baseline
        trend_time_constant: 5.0 # seconds; the slope of a drifting rest level (Holt's trend)
        max_hold: 45.0           # seconds pressed without rest: a moved rest level, not a touch
        rest_settle: 3.0         # seconds pressed, then touches riding on a floor: the floor is the rest level
      gesture_gap: 0.6           # seconds between contacts of one gesture
      sensors:                   # row order of a samples array
        - {id: head, position: HEAD, neighbours: [left-hand, right-hand, abdomen]}
        - {id: left-hand, position: LEFT-HAND, neighbours: [abdomen, left-foot]}
        - {id: right-hand, position: RIGHT-HAND, neighbours: [abdomen, right-foot]}
        - {id: left-foot, position: LEFT-FOOT, neighbours: [abdomen]}
        - {id: right-foot, position: RIGHT-FOOT, neighbours: [abdomen]}
        - {id: abdomen, position: ABDOMEN}
      gestures:                  # first matching rule names a group of contacts
        - {gesture: STROKE, min_sensors: 2, description: movement across neighbouring sensors}
        - {gesture: HOLD, min_duration: 1.5, description: one long contact}
        - {gesture: PAT, min_count: 2, max_duration: 0.5, description: repeated short contacts}
        - {gesture: TAP, max_count: 1, max_duration: 0.5, description: one short contact}
        - {gesture: STROKE, min_duration: 0.5, max_duration: 1.5, description: a sustained contact on one sensor}
    microphone:
      description: Mono microphone at 44.1 kHz (paper 001 §4.1).
      sample_rate: 44100
      channels: 1
      min_sample_rate: 8000      # recordings below are refused; others are analysed at their rate
      clip_level: 0.999          # |sample| counted as clipped
      pitch:
        # YIN candidates joined by a Viterbi path (Boersma 1993's path finder, as in Praat and
        # pYIN); `tracker: praat` uses Praat itself (the `praat` extra) with these numbers.
        tracker: yin
        fmin: 60.0               # Hz; a human voice lies within 60..500 Hz
        fmax: 500.0
        window: 0.025            # s integration window
        hop: 0.01                # s between frames
        analysis_rate: 8000.0    # Hz; decimated by the whole factor bringing the rate nearest this
        candidates: 5            # deepest d'(τ) minima per frame the path chooses from
        octave_cost: 0.02        # strength bonus per octave up (undertones lose; Praat: 0.01)
        octave_jump_cost: 0.35   # path cost per octave of a voiced step (per 10 ms; Praat's)
        voiced_unvoiced_cost: 0.14   # path cost of a voicing change (per 10 ms; Praat's)
        voicing_threshold: 0.45  # strength of the unvoiced choice: 1 − d' must beat it
        energy_gate_db: -50.0    # dBFS; quieter frames add up to 2 to the unvoiced strength
        lookahead: 0.15          # s of later frames seen before a frame is decided
        pitch_memory: 0.1        # s; a voice resuming after a gap is held to the pitch it left
      features:
        window: 1.0              # s: "average pitch in the last second" (paper 001 §3.2)
        min_voiced_frames: 3     # fewer voiced frames in the window: no pitch summaries
        mode_bin_cents: 100.0    # a semitone per histogram bin for the mode pitch
      pitch_bands:               # mean pitch → low / medium / high (paper 001 §3.2)
        - {name: low, low: 0.0, high: 150.0}
        - {name: medium, low: 150.0, high: 300.0}
        - {name: high, low: 300.0}
      rhythm:
        window: 6.0              # s of onset envelope the tempo is taken over
        frame: 0.023             # s spectral frame of the onset envelope
        bpm_min: 40.0
        bpm_max: 240.0
        prior_bpm: 120.0         # log-normal tempo prior against octave errors
        prior_octaves: 1.0
        min_confidence: 0.35     # below this, no BPM (speech has no tempo)
        peak_ratio: 10.0         # onsets must reach this many times the envelope's median (tones: no tempo)
        band_peak_ratio: 12.0    # … or the accent band's rises this many times their 75th percentile (drums in noise)
        double_ratio: 0.25       # half the beat lag this periodic: the faster level is the beat
        spread_ratio: 10.0       # in noise: onsets this many times the floor's spread above its median …
        min_rise: 20.0           # … and at least this much flux above it (tones' ripple stays below)
        accent_hz: 250.0         # the accent band (kick and snare bodies) lies below this
        accent_floor: 0.05       # accent rises are compressed as log(1 + rise / (floor × 99th percentile))
        accent_noise: 1.0        # … above this many times their 75th percentile (the noise's and hats' level)
        accent_share: 0.05       # the accent band counts when its rises reach this share of the whole spectrum's
        accent_ratio: 0.5        # an off-beat with this share of the on-beat's accent is a beat of its own
        tatum_ratio: 1.5         # … or with flux this many times the weaker on-beat's (a snare, not a hi-hat)
        kick_ratio: 0.1          # … or with this share of the on-beat's accent …
        kick_share: 0.6          # … of which this share of its whole-spectrum rise (a kick under a loud snare)
        smooth: 0.01             # s: the accent band is blurred by this much before its periodicity (played timing)
        band_min_confidence: 0.42  # … and then needs this confidence (a voice's syllables reach 0.39 blurred)
        body_hz: 2000.0          # a drum's body (kick, snare shell, clap) lies below this …
        body_leak: 3.0           # … beyond this many times a flat spectrum's share there (noise-like hats: none)
        body_ratio: 3.0          # an off-beat whose body rise is this many times the quarter positions' is a beat …
        body_min: 0.1            # … when it is also this share of the on-beat's (a quiet snare under hats)
        off_contrast: 3.0        # an off-beat whose accent rise is this many times the quieter quarter position's …
        off_min: 0.05            # … and this share of the on-beat's is a beat (a quiet snare)
        beat_min: 58.0           # the beat level people tap: a tempo is taken by octaves into
        beat_max: 156.0          # … beat_min … beat_max (at least an octave wide)
        own_periodicity: 0.1     # the beat must repeat itself this much (a looped clip's period is no beat)
        whole_peak_ratio: 12.0   # … or the whole spectrum's amplitude rises this many times their 75th percentile (clicks in noise)
    camera:
      description: Webcam 640×480, 24-bit colour, 10 fps (paper 001 §4.1).
      width: 640
      height: 480
      fps: 10.0
      analysis_stride: 2         # every 2nd pixel for motion and brightness
      pixel_threshold: 25        # grey levels a pixel must change to count as motion
      face:
        scale: 0.4               # detect faces on a 0.4-size image (256×192 for 640×480)
        min_size: 0.12           # smallest face, as a fraction of the frame width (77 px of 640)
        scale_factor: 1.1
        min_neighbors: 4         # overlapping detections a face needs (fewer: more faces, more false ones)
      motion:
        window: 7                # steps: "computed over a seven step period" (paper 001 §3.2)
        still_px: 1.5            # mean face motion below this (px/step) is no motion
        continuous_consistency: 0.6   # |Σv| / Σ|v| at or above this is continuous, else jitter
      tracking:                  # the face is followed, not re-detected (see docs/devices.md)
        search: 0.5              # detect within this many face sizes around the track (full resolution)
        detect_every: 5          # frames between detections while registration holds the face
        gate: 0.35               # a box counts when its centre is within this many face widths ...
        size_ratio: 1.3          # ... and its width within this ratio of the track's
        max_jump: 0.5            # face widths per frame beyond which a displacement is rejected
        lost_after: 3            # frames without the face before the track is dropped
        anchor: 0.05             # share of the way a consistent box pulls the track per frame
        min_peak: 0.05           # phase-correlation peak below which registration is not trusted
        min_texture: 4.0         # grey-level spread a patch needs to be registered
        min_cutoff: 1.0          # Hz: one-euro filter on detector centres (no texture to register)
        beta: 0.5                # one-euro speed coefficient (s/px: the cut-off rises with speed)
