kind: conditional-questions
version: 1
description: The conditional questions of paper 000 (Section 3, Tables 1-4).
defaults:
  answer_window: 10.0
questions:
  QUESTION/TEMPERATURE/COLD:
    description: Example 3.1 and Table 3; whether the human is cold.
    speech:
      - "Is it cold now?"                    # the paper's phrasing first
      - "Do you feel cold right now?"
      - "Is it chilly for you at the moment?"
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
    reply:
      AFFIRMATIVE:
        - when: [FEEL, COLD]                 # Example 3.1: "I feel cold"
          text: "It is better to turn on heating."
        - "Thanks, how nice of you."         # Table 3: "yes", "sure"
      NOTHING: "Oh, you might not hear."
      NEGATIVE: "I think you are exciting now."
      OTHERS:                                # GIR: an off-topic answer gets its intention's reply
        - text: "Sleeping and eating is very important"
          gir: true
  REQUEST/TOUCH/HEAD:
    description: Tables 1, 2 and 4; the robot asks to have its head stroked.
    speech:
      - "I have a headache. Please stroke my head."   # the paper's phrasing first
      - "My head hurts. Would you stroke my head, please?"
      - "I've got a headache. Could you stroke my head for me?"
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS, TOUCHED, MIS-TOUCHED, NON-TOUCHED]
    touch: HEAD
    priority: PAPER-TABLE-2
    reply:                                   # Table 1 (DBC only): REPLY(C_u1)
      AFFIRMATIVE: "Thanks, how nice of you. I can forget a headache."
      NOTHING: "Oh, you might not hear."
      NEGATIVE: "Don't you want to touch me? I'm sad."
      OTHERS: "You don't feel like touching me, do you?"
    cells:                                   # Table 4: REPLY(C_a1) and REPLY(C_u1) per cell
      AFFIRMATIVE:
        TOUCHED:
          action: "Thanks, how nice of you. I can forget a headache."
          utterance: "Thank you for trying to touch me."
        MIS-TOUCHED:
          action: "It is my {touched}, but I'm happy."
          utterance: "Thank you for trying to touch me."
        NON-TOUCHED: {action: null}
      NOTHING:
        TOUCHED: {action: "I think I feel better. Thank you."}
        MIS-TOUCHED: {action: "That is not the place I want, but I'm happy."}
        NON-TOUCHED: {action: null}
      NEGATIVE:
        TOUCHED: {action: "I'm happy because you touch me, though."}
        MIS-TOUCHED: {action: "I knew you are sweet. I'm happy."}
        NON-TOUCHED: {action: null}
      OTHERS:
        TOUCHED: {action: "My headache has gone because you touched me."}
        MIS-TOUCHED: {action: "You touch my {touched}, but you make me happy by your action."}
        NON-TOUCHED: {action: null}
