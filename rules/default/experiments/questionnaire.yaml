kind: questionnaire
version: 1
description: >
  The semantic-differential (SD) questionnaire of paper 000, Section 4.1: 16 adjective pairs
  (Table 6) rated on a 1-7 scale, grouped into a familiarity and an enjoyment factor, and the
  test conditions TC_1 ... TC_13 (Table 5). FFV and EFV are the percentages of the total
  ratings over each factor's items.

  Table 6 prints the 16 pairs in one cell and the three factor labels ("familiarity",
  "enjoyment", "familiarity and enjoyment") in the next, so which pair belongs to which factor
  is not printed. The reading chosen here keeps the printed order and splits it into three
  contiguous groups where the adjectives change character: pairs 1-9 (kind ... altruistic)
  are familiarity, 10-13 (exciting, pleasant, likable, interesting) enjoyment, and 14-16
  (good, friendly, pretty) count for both factors. So FFV is over 12 items and EFV over 7.
  Change the `factors:` lists below (or override this questionnaire in a rule set that
  extends the default) to use another reading.

  Every pair is printed positive pole first; responses are taken as already scored so that
  7 is the positive pole (`high: positive`). A sheet that puts 7 at the second printed
  adjective is `high: second`, and the first-printed (positive) poles are reverse-scored.
  "frank, right" is printed so in the paper (probably a translation slip for an opposite of
  frank such as "reserved"); the pair is kept as printed.
questionnaires:
  paper-000-sd:
    description: Table 6 of paper 000, on the 1-7 SD scale, 7 = the positive pole.
    scale: {min: 1, max: 7, high: positive}
    score: of-maximum
    factors:
      familiarity: {label: FFV, description: Familiarity Factor Value}
      enjoyment: {label: EFV, description: Enjoyment Factor Value}
    items:
      kind-cruel: {pair: [kind, cruel], positive: kind, factors: [familiarity]}
      favorable-unfavorable: {pair: [favorable, unfavorable], positive: favorable, factors: [familiarity]}
      safe-dangerous: {pair: [safe, dangerous], positive: safe, factors: [familiarity]}
      warm-cold: {pair: [warm, cold], positive: warm, factors: [familiarity]}
      frank-right: {pair: [frank, right], positive: frank, factors: [familiarity]}
      distinct-vague: {pair: [distinct, vague], positive: distinct, factors: [familiarity]}
      accessible-inaccessible: {pair: [accessible, inaccessible], positive: accessible, factors: [familiarity]}
      light-dark: {pair: [light, dark], positive: light, factors: [familiarity]}
      altruistic-selfish: {pair: [altruistic, selfish], positive: altruistic, factors: [familiarity]}
      exciting-dull: {pair: [exciting, dull], positive: exciting, factors: [enjoyment]}
      pleasant-unpleasant: {pair: [pleasant, unpleasant], positive: pleasant, factors: [enjoyment]}
      likable-dislikeable: {pair: [likable, dislikeable], positive: likable, factors: [enjoyment]}
      interesting-boring: {pair: [interesting, boring], positive: interesting, factors: [enjoyment]}
      good-bad: {pair: [good, bad], positive: good, factors: [familiarity, enjoyment]}
      friendly-unfriendly: {pair: [friendly, unfriendly], positive: friendly, factors: [familiarity, enjoyment]}
      pretty-ugly: {pair: [pretty, ugly], positive: pretty, factors: [familiarity, enjoyment]}
    conditions:
      # Table 5: the answer and touch attributes the subject was told to give.
      TC1: {answer: AFFIRMATIVE, touch: TOUCHED}
      TC2: {answer: AFFIRMATIVE, touch: MIS-TOUCHED}
      TC3: {answer: AFFIRMATIVE, touch: NON-TOUCHED, description: the subject really does not touch}
      TC4: {answer: NOTHING, touch: TOUCHED}
      TC5: {answer: NOTHING, touch: MIS-TOUCHED}
      TC6: {answer: NOTHING, touch: NON-TOUCHED}
      TC7: {answer: NEGATIVE, touch: TOUCHED}
      TC8: {answer: NEGATIVE, touch: MIS-TOUCHED}
      TC9: {answer: NEGATIVE, touch: NON-TOUCHED}
      TC10: {answer: OTHERS, touch: TOUCHED}
      TC11: {answer: OTHERS, touch: MIS-TOUCHED}
      TC12: {answer: OTHERS, touch: NON-TOUCHED}
      TC13: {answer: AFFIRMATIVE, touch: NON-TOUCHED, description: the subject touches but the robot fails to recognise it}
    robots:
      A: {policy: combined, description: the proposed method (dialogue and touch combined)}
      B: {policy: tbc, description: touch only (TBC)}
