kind: session-script
version: 1
description: >
  Paper 000 §4.1, "An Experiment for Impressions of Robot Responses", as a session script.
  "For all TC_n, the experiment is carried out by the following steps: 1) Answers are provided
  to a subject. 2) Robot X (X = A or B) requests touch actions. 3) The subject answers.
  4) Robot X gives responses. 5) The subject writes answers on a questionnaire sheet about
  robot X. 6) Repeat steps from 1 to 5 for robot Y (Y = B or A)."
  One session is one robot for one subject: robot A is `policy: combined` (the default here),
  robot B is `tbc` (create the session with {"script": "paper-000", "policy": "tbc"}). The
  counterbalanced order ("For 6 subjects, X and Y are assigned by A and B, respectively. For 5
  subjects, the reversed assignment is carried out.") is the study's, not one session's.
  Reading: the request is Table 4's "I have a headache. Please stroke my head"
  (REQUEST/TOUCH/HEAD); the pause after each reply is the questionnaire sheet (step 5), 60 s
  here — the paper gives no time; the answer window is the question's own.
scripts:
  paper-000:
    description: Paper 000 §4.1, one robot for one subject, TC_1 to TC_13 (Table 5).
    policy: combined
    profile: default
    speech_order: random
    steps:
      - ask: REQUEST/TOUCH/HEAD
        repeat: 13
        pause: 60
        note: the subject fills in the questionnaire about this robot (paper 000 §4.1 step 5)
