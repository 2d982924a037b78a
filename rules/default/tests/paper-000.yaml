kind: dialogue-tests
version: 1
description: The replies paper 000 prints (Tables 1-3, Example 3.1, robot B of Section 4.1), as rule tests.
  Run them with `empathy-rules test`.
tests:
- name: 'Table 2, case 1: AFFIRMATIVE x TOUCHED'
  question: REQUEST/TOUCH/HEAD
  utterance: O.K. I will do it
  touches:
  - head
  expect:
    answer: AFFIRMATIVE
    touch: TOUCHED
    reply: Thanks, how nice of you. I can forget a headache.
- name: 'Table 2, case 2: NOTHING x TOUCHED'
  question: REQUEST/TOUCH/HEAD
  touches:
  - head
  expect:
    answer: NOTHING
    touch: TOUCHED
    reply: I think I feel better. Thank you.
- name: 'Table 2, case 3: NEGATIVE x TOUCHED'
  question: REQUEST/TOUCH/HEAD
  utterance: I don't want to touch.
  touches:
  - head
  expect:
    answer: NEGATIVE
    touch: TOUCHED
    reply: I'm happy because you touch me, though.
- name: 'Table 2, case 4: OTHERS x TOUCHED'
  question: REQUEST/TOUCH/HEAD
  utterance: I am tired.
  touches:
  - head
  expect:
    answer: OTHERS
    touch: TOUCHED
    reply: My headache has gone because you touched me.
- name: 'Table 2, case 5: AFFIRMATIVE x MIS-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  utterance: O.K. I will do it
  touches:
  - left hand
  expect:
    answer: AFFIRMATIVE
    touch: MIS-TOUCHED
    reply: Thank you for trying to touch me.
- name: 'Table 2, case 6: NOTHING x MIS-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  touches:
  - left hand
  expect:
    answer: NOTHING
    touch: MIS-TOUCHED
    reply: That is not the place I want, but I'm happy.
- name: 'Table 2, case 7: NEGATIVE x MIS-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  utterance: I don't want to touch.
  touches:
  - left hand
  expect:
    answer: NEGATIVE
    touch: MIS-TOUCHED
    reply: I knew you are sweet. I'm happy.
- name: 'Table 2, case 8: OTHERS x MIS-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  utterance: I am tired.
  touches:
  - left hand
  expect:
    answer: OTHERS
    touch: MIS-TOUCHED
    reply: You touch my left hand, but you make me happy by your action.
- name: 'Table 2, case 9: AFFIRMATIVE x NON-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  utterance: O.K. I will do it
  expect:
    answer: AFFIRMATIVE
    touch: NON-TOUCHED
    reply: Thanks, how nice of you. I can forget a headache.
- name: 'Table 2, case 10: NOTHING x NON-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  expect:
    answer: NOTHING
    touch: NON-TOUCHED
    reply: Oh, you might not hear.
- name: 'Table 2, case 11: NEGATIVE x NON-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  utterance: I don't want to touch.
  expect:
    answer: NEGATIVE
    touch: NON-TOUCHED
    reply: Don't you want to touch me? I'm sad.
- name: 'Table 2, case 12: OTHERS x NON-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  utterance: I am tired.
  expect:
    answer: OTHERS
    touch: NON-TOUCHED
    reply: You don't feel like touching me, do you?
- name: 'Table 1 (DBC only): AFFIRMATIVE'
  question: REQUEST/TOUCH/HEAD
  policy: dbc
  utterance: O.K. I will do it
  touches:
  - head
  expect:
    answer: AFFIRMATIVE
    touch: null
    reply: Thanks, how nice of you. I can forget a headache.
- name: 'Table 1 (DBC only): NOTHING'
  question: REQUEST/TOUCH/HEAD
  policy: dbc
  touches:
  - head
  expect:
    answer: NOTHING
    touch: null
    reply: Oh, you might not hear.
- name: 'Table 1 (DBC only): NEGATIVE'
  question: REQUEST/TOUCH/HEAD
  policy: dbc
  utterance: I don't want to touch.
  touches:
  - head
  expect:
    answer: NEGATIVE
    touch: null
    reply: Don't you want to touch me? I'm sad.
- name: 'Table 1 (DBC only): OTHERS'
  question: REQUEST/TOUCH/HEAD
  policy: dbc
  utterance: I am tired.
  touches:
  - head
  expect:
    answer: OTHERS
    touch: null
    reply: You don't feel like touching me, do you?
- name: 'Robot B (TBC only), Section 4.1: TOUCHED'
  question: REQUEST/TOUCH/HEAD
  policy: tbc
  utterance: O.K. I will do it
  touches:
  - head
  expect:
    answer: null
    touch: TOUCHED
    reply: Thank you for touching me
- name: 'Robot B (TBC only), Section 4.1: MIS-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  policy: tbc
  utterance: O.K. I will do it
  touches:
  - left hand
  expect:
    answer: null
    touch: MIS-TOUCHED
    reply: That is not the place I want
- name: 'Robot B (TBC only), Section 4.1: NON-TOUCHED'
  question: REQUEST/TOUCH/HEAD
  policy: tbc
  utterance: O.K. I will do it
  expect:
    answer: null
    touch: NON-TOUCHED
    reply: Don't you want to touch me? I'm sad.
- name: 'Table 3: yes'
  question: QUESTION/TEMPERATURE/COLD
  utterance: 'yes'
  expect:
    answer: AFFIRMATIVE
    reply: Thanks, how nice of you.
- name: 'Table 3: sure'
  question: QUESTION/TEMPERATURE/COLD
  utterance: sure
  expect:
    answer: AFFIRMATIVE
    reply: Thanks, how nice of you.
- name: 'Table 3: no answer'
  question: QUESTION/TEMPERATURE/COLD
  expect:
    answer: NOTHING
    reply: Oh, you might not hear.
- name: 'Table 3: I feel hot'
  question: QUESTION/TEMPERATURE/COLD
  utterance: I feel hot
  expect:
    answer: NEGATIVE
    reply: I think you are exciting now.
- name: 'Table 3: no'
  question: QUESTION/TEMPERATURE/COLD
  utterance: 'no'
  expect:
    answer: NEGATIVE
    reply: I think you are exciting now.
- name: 'Table 3: it is hot'
  question: QUESTION/TEMPERATURE/COLD
  utterance: it is hot
  expect:
    answer: NEGATIVE
    reply: I think you are exciting now.
- name: 'Table 3: I don''t feel cold'
  question: QUESTION/TEMPERATURE/COLD
  utterance: I don't feel cold
  expect:
    answer: NEGATIVE
    reply: I think you are exciting now.
- name: 'Table 3: I''m tired now'
  question: QUESTION/TEMPERATURE/COLD
  utterance: I'm tired now
  expect:
    answer: OTHERS
    reply: Sleeping and eating is very important
- name: 'Table 3: Hungry'
  question: QUESTION/TEMPERATURE/COLD
  utterance: Hungry
  expect:
    answer: OTHERS
    reply: Sleeping and eating is very important
- name: 'Table 3: I have no money'
  question: QUESTION/TEMPERATURE/COLD
  utterance: I have no money
  expect:
    answer: OTHERS
    reply: Sleeping and eating is very important
- name: 'Example 3.1: I feel cold'
  question: QUESTION/TEMPERATURE/COLD
  utterance: I feel cold
  expect:
    answer: AFFIRMATIVE
    reply: It is better to turn on heating.
