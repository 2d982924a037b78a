kind: concept-hierarchy
version: 1
description: >
  Core concepts of the conversation algorithm (paper 000, Section 3). Names are the paper's:
  <AFFIRMATIVE> is AFFIRMATIVE, <MIS-TOUCHED> is MIS-TOUCHED.
concepts:
  # -- attributes of a human's answer: CONDITION(c_qi) of every conditional question ----------
  ANSWER:
    description: Attributes MATCH gives a human's answer to a conditional question.
  AFFIRMATIVE:
    is_a: ANSWER
    contrast: NEGATIVE
    description: An affirmative answer, such as "yes" or "O.K. I will do it".
  NEGATIVE:
    is_a: ANSWER
    description: A negative answer, gainsaying the question, such as "no" or "I don't want to touch".
  NOTHING:
    is_a: ANSWER
    description: No answer within the answer window.
  OTHERS:
    is_a: ANSWER
    description: An answer with no relation to the question, understood by GIR ("I am tired").
  # -- attributes of a touch action: CONDITION(c_qi) of a touch-based request ------------------
  TOUCH-RESULT:
    description: Attributes MATCH gives the touch action that answers a touch request.
  TOUCHED:
    is_a: TOUCH-RESULT
    description: The requested position was touched; the human action is complete.
  MIS-TOUCHED:
    is_a: TOUCH-RESULT
    description: Another position than the requested one was touched.
  NON-TOUCHED:
    is_a: TOUCH-RESULT
    description: No position was touched.
  # -- speech acts of the robot: the first concept of a question intention c_qi ----------------
  SPEECH-ACT:
    description: What a robot's utterance does.
  QUESTION:
    is_a: SPEECH-ACT
    description: The robot asks about the human's state (QUESTION/TEMPERATURE/COLD).
  REQUEST:
    is_a: SPEECH-ACT
    description: The robot asks the human to do something (REQUEST/TOUCH/HEAD).
  # -- actions ----------------------------------------------------------------------------------
  ACTION:
    description: Things a human can do to or with the robot.
  TOUCH:
    is_a: ACTION
    description: Physical contact with the robot's body.
  STROKE:
    is_a: TOUCH
    label: stroke
  PAT:
    is_a: TOUCH
  HOLD:
    is_a: TOUCH
  SHAKE-HANDS:
    is_a: TOUCH
    label: shake hands
  # -- positions on the robot's body (paper 000, Figure 2: head, four limbs, abdomen) ----------
  POSITION:
    description: A place on the robot's body where a touch can be sensed or requested.
  HEAD:
    is_a: POSITION
  LIMB:
    is_a: POSITION
  ARM:
    is_a: LIMB
  HAND:
    is_a: ARM
  LEFT-HAND:
    is_a: HAND
    label: left hand
  RIGHT-HAND:
    is_a: HAND
    label: right hand
  LEG:
    is_a: LIMB
  FOOT:
    is_a: LEG
  LEFT-FOOT:
    is_a: FOOT
    label: left foot
  RIGHT-FOOT:
    is_a: FOOT
    label: right foot
  ABDOMEN:
    is_a: POSITION
    synonyms: [BELLY, TUMMY]
  # -- states a conditional question asks about -------------------------------------------------
  STATE:
    description: States of a person that questions ask about and answers report.
  BODILY-STATE:
    is_a: STATE
  TEMPERATURE:
    is_a: BODILY-STATE
    description: How warm a person feels.
  COLD:
    is_a: TEMPERATURE
    contrast: HOT
    synonyms: [CHILLY]
  HOT:
    is_a: TEMPERATURE
  TIRED:
    is_a: BODILY-STATE
  EXPERIENCE:
    description: Verbs of perceiving and feeling.
  FEEL:
    is_a: EXPERIENCE
    description: Feeling a state ("I feel cold" is [FEEL, COLD]).
