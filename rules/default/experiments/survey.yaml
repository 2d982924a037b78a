kind: survey
version: 1
description: >
  Paper 001 §4.3: "we also performed a survey asking which was the hardest and which was the
  easiest condition. The survey also asked which type of feedback was the most useful, and what
  feedback would they like to see." The paper prints no wording; these are ours.
surveys:
  paper-001:
    description: The emotional robot's closing survey, one answer per question (several for would_like).
    groups: [motion, motion+face, motion+score, motion+face+score]
    conditions: [low, medium, high, either]
    channels: [motion, face, score]
    questions:
      hardest: {text: Which desired behaviour was the hardest to find?, options: conditions}
      easiest: {text: Which desired behaviour was the easiest to find?, options: conditions}
      most_useful: {text: Which feedback from the robot was the most useful?, options: channels}
      would_like:
        text: What feedback would you like to see (that you did not have)?
        options: [motion, face, score, nothing]
        multiple: true
