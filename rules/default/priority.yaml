kind: priority-tables
version: 1
description: >
  PRIORITY(C_u1, C_a1) of paper 000. Section 3 says touch results have priority over dialogue
  results, except that the dialogue result wins over NON-TOUCHED (whose REPLY(C_a1) is NULL in
  Table 4). Table 2 (the replies the robot actually speaks) agrees with that rule in eleven
  cells; for AFFIRMATIVE × MIS-TOUCHED it speaks "Thank you for trying to touch me.", which
  Table 4 lists as REPLY(C_u1). PAPER-TABLE-2 reproduces Table 2 and is the default of the
  bundled questions; PAPER-TABLE-4 is the rule exactly as Section 3 states it.
tables:
  PAPER-TABLE-2:
    description: Table 2's final replies (Cases 1-12); the dialogue wins AFFIRMATIVE × MIS-TOUCHED.
    cells:
      AFFIRMATIVE:
        TOUCHED: {use: action, case: 1}
        MIS-TOUCHED: {use: utterance, case: 5, note: "Table 2 and Case 5 speak REPLY(C_u1) here"}
        NON-TOUCHED: {use: utterance, case: 9}
      NOTHING:
        TOUCHED: {use: action, case: 2}
        MIS-TOUCHED: {use: action, case: 6}
        NON-TOUCHED: {use: utterance, case: 10}
      NEGATIVE:
        TOUCHED: {use: action, case: 3}
        MIS-TOUCHED: {use: action, case: 7}
        NON-TOUCHED: {use: utterance, case: 11}
      OTHERS:
        TOUCHED: {use: action, case: 4}
        MIS-TOUCHED: {use: action, case: 8}
        NON-TOUCHED: {use: utterance, case: 12}
  PAPER-TABLE-4:
    description: Section 3's rule as stated; touch wins every cell but NON-TOUCHED.
    cells:
      AFFIRMATIVE:
        TOUCHED: {use: action, case: 1}
        MIS-TOUCHED: {use: action, case: 5}
        NON-TOUCHED: {use: utterance, case: 9}
      NOTHING:
        TOUCHED: {use: action, case: 2}
        MIS-TOUCHED: {use: action, case: 6}
        NON-TOUCHED: {use: utterance, case: 10}
      NEGATIVE:
        TOUCHED: {use: action, case: 3}
        MIS-TOUCHED: {use: action, case: 7}
        NON-TOUCHED: {use: utterance, case: 11}
      OTHERS:
        TOUCHED: {use: action, case: 4}
        MIS-TOUCHED: {use: action, case: 8}
        NON-TOUCHED: {use: utterance, case: 12}
