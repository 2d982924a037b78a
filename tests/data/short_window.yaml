kind: conditional-questions
version: 1
questions:
  QUESTION/THIRSTY:
    speech: ["Are you thirsty?"]
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
    answer_window: 2.5
    reply:
      AFFIRMATIVE: "Let me bring you some water."
      NEGATIVE: "Good."
      NOTHING: "Are you thirsty?"
      OTHERS: "Please drink enough water."
