kind: policies
version: 1
description: >
  How the robot decides its reply. `combined` is the proposal of paper 000 (robot A);
  `tbc` and `dbc` are the baselines it was compared with (Section 4).
policies:
  combined:
    description: Robot A. The Conversation Algorithm of Section 3 (Steps 1-5) fusing speech and touch.
    speech: true
    touch: true
    touch_selection: requested
  tbc:
    description: >
      Robot B of Section 4.1: decides by the touch action only. On a question that requests
      no touch it has nothing to judge and answers as if nothing was touched.
    speech: false
    touch: true
    touch_selection: requested
    touch_replies:
      TOUCHED: "Thank you for touching me"
      MIS-TOUCHED: "That is not the place I want"
      NON-TOUCHED: "Don't you want to touch me? I'm sad."
  dbc:
    description: >
      Speech only (the DBC robot of Section 4.2): Step 3 for every question; a touch request
      gets the question's REPLY(C_u1) (Table 1).
    speech: true
    touch: false
