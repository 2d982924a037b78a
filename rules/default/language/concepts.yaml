kind: concept-hierarchy
version: 1
description: >
  Concepts of the language layer: the 81 speech intentions (each intention id is a
  concept, placed under an intention group) and the concepts the English vocabulary maps
  words to. The core concepts (AFFIRMATIVE, COLD, HOT, FEEL, TIRED, HEAD ...) live in
  rules/default/concepts.yaml.
concepts:
  # -- kinds of answer beyond the four attributes ---------------------------------------------
  RESPONSE: {description: "What an answer does besides affirming or gainsaying."}
  UNCERTAIN: {is_a: RESPONSE, description: "Neither yes nor no: maybe, I don't know."}
  REPEAT: {is_a: RESPONSE, description: "Asking the robot to say it again."}
  AGREE: {is_a: [RESPONSE, AFFIRMATIVE], contrast: DISAGREE}
  DISAGREE: {is_a: [RESPONSE, NEGATIVE]}
  LATER: {is_a: [RESPONSE, NEGATIVE], description: "Postponing: not now, later."}
  PUT-OFF: {is_a: LATER, description: "Later, another time: what it follows is about then, not now."}
  REFUSE: {is_a: [RESPONSE, NEGATIVE]}
  OFFER: {is_a: [RESPONSE, AFFIRMATIVE], description: "Here you go."}
  # -- evaluations and states -----------------------------------------------------------------
  EVALUATION: {description: "Good or bad, of oneself or of something."}
  GOOD: {is_a: [EVALUATION, COMFORT], contrast: BAD}
  BAD: {is_a: EVALUATION}
  QUALITY: {description: "What a person says the robot is like."}
  GOOD-QUALITY: {is_a: QUALITY, contrast: BAD-QUALITY}
  BAD-QUALITY: {is_a: QUALITY}
  RIGHT: {is_a: EVALUATION, contrast: WRONG}
  WRONG: {is_a: EVALUATION}
  WARM: {is_a: HOT}
  FREEZING: {is_a: COLD}
  HUNGRY: {is_a: BODILY-STATE, contrast: FULL}
  FULL: {is_a: BODILY-STATE}
  THIRSTY: {is_a: BODILY-STATE}
  SLEEPY: {is_a: BODILY-STATE}
  PAIN: {is_a: BODILY-STATE}
  HEADACHE: {is_a: PAIN}
  ILL: {is_a: BODILY-STATE, contrast: FINE}
  FINE: {is_a: [BODILY-STATE, GOOD, COMFORT]}
  DIZZY: {is_a: BODILY-STATE}
  TOILET: {is_a: BODILY-STATE, description: "Needing the toilet."}
  FEELING: {is_a: STATE, description: "Emotions a person reports."}
  HAPPY: {is_a: FEELING, contrast: SAD}
  SAD: {is_a: FEELING}
  LONELY: {is_a: FEELING}
  BORED: {is_a: FEELING}
  WORRIED: {is_a: FEELING, contrast: CALM}
  SCARED: {is_a: FEELING}
  ANGRY: {is_a: FEELING}
  CALM: {is_a: [FEELING, COMFORT]}
  EXCITED: {is_a: FEELING}
  SURPRISED: {is_a: FEELING}
  EMBARRASSED: {is_a: FEELING}
  AGE: {is_a: STATE}
  # -- social acts ----------------------------------------------------------------------------
  SOCIAL: {description: "Words of social formulas."}
  GREETING: {is_a: SOCIAL}
  FAREWELL: {is_a: SOCIAL}
  THANKS: {is_a: SOCIAL}
  APOLOGY: {is_a: SOCIAL}
  WELCOME: {is_a: SOCIAL}
  BAKING: {is_a: [HOT, BUSY-WITH], description: "\"I'm baking\": hot, or busy baking (an excuse to a request)."}
  HERE-YOU-ARE: {is_a: RESPONSE, description: "\"Here!\" alone, holding something out: a yes to a request only."}
  FINE-BY-ME: {is_a: FINE, description: "\"Fine\" alone: at ease to a question, a yes to a request."}
  NO-TROUBLE: {is_a: WELCOME, description: "No worries: you're welcome, and a yes to a request."}
  AFFECTION: {is_a: SOCIAL}
  PRAISE: {is_a: SOCIAL}
  COMPLAINT: {is_a: SOCIAL}
  ARRIVE: {is_a: SOCIAL}
  LEAVE: {is_a: SOCIAL}
  TIME-OF-DAY: {description: "Parts of the day."}
  MORNING: {is_a: TIME-OF-DAY}
  AFTERNOON: {is_a: TIME-OF-DAY}
  EVENING: {is_a: TIME-OF-DAY}
  NIGHT: {is_a: TIME-OF-DAY}
  # -- function words ---------------------------------------------------------------------------
  WH-WORD: {description: "Question words."}
  WHAT: {is_a: WH-WORD}
  HOW: {is_a: WH-WORD}
  WHY: {is_a: WH-WORD}
  WHERE: {is_a: WH-WORD}
  WHEN: {is_a: WH-WORD}
  WHO: {is_a: WH-WORD}
  MODALITY: {description: "Will, can, must."}
  WILL: {is_a: MODALITY}
  CAN: {is_a: MODALITY}
  SHOULD: {is_a: MODALITY, description: "Should, ought: a duty (\"I shouldn't\" is neither yes nor no)."}
  ABLE: {is_a: CAN, description: "\"Can\": being able to (\"can you sing?\" asks it); \"could\" is CAN."}
  WANT: {is_a: EXPERIENCE}
  PREFERENCE: {description: "Liking and disliking."}
  LIKE: {is_a: PREFERENCE, contrast: DISLIKE}
  DISLIKE: {is_a: [PREFERENCE, NEGATIVE]}
  # -- actions and activities -----------------------------------------------------------------
  DO: {is_a: ACTION}
  TRY: {is_a: ACTION}
  GIVE: {is_a: ACTION}
  COME: {is_a: ACTION}
  ACTIVITY: {description: "Things people do in a day."}
  EAT: {is_a: ACTIVITY}
  DRINK: {is_a: ACTIVITY}
  SLEEP: {is_a: ACTIVITY}
  GO: {is_a: ACTIVITY}
  WALK: {is_a: OUTING}
  OUTING: {is_a: ACTIVITY}
  SKILL: {description: "What one can be able to do: sing, play, an instrument."}
  SING: {is_a: [ACTIVITY, SKILL]}
  TELL: {is_a: ACTIVITY}
  SAY: {is_a: ACTIVITY}
  HEAR: {is_a: ACTIVITY}
  KNOW: {is_a: ACTIVITY}
  HELP: {is_a: ACTIVITY}
  CALL: {is_a: ACTIVITY}
  PLAY: {is_a: [ACTIVITY, SKILL]}
  LISTEN: {is_a: ACTIVITY}
  REMIND: {is_a: ACTIVITY}
  REMEMBER: {is_a: [ACTIVITY, MEMORY]}
  TALK: {is_a: ACTIVITY}
  WATCH: {is_a: [ACTIVITY, BUSY-WITH]}
  STOP: {is_a: ACTIVITY}
  MISS: {is_a: ACTIVITY}
  VISIT: {is_a: ACTIVITY}
  COOK: {is_a: [ACTIVITY, FOOD, BUSY-WITH]}
  HOBBY: {is_a: ACTIVITY}
  WORK: {is_a: [ACTIVITY, BUSY-WITH]}
  BE-QUIET: {is_a: ACTIVITY, label: "be quiet"}
  # -- things and topics ----------------------------------------------------------------------
  TOPIC: {description: "Everyday topics."}
  FAMILY: {is_a: TOPIC}
  FOOD: {is_a: TOPIC}
  SWEETS: {is_a: FOOD}
  CHOCOLATE: {is_a: SWEETS, synonyms: [CHOCOLATES]}
  BEVERAGE: {is_a: FOOD}
  WEATHER: {is_a: TOPIC}
  MONEY: {is_a: TOPIC}
  HEALTH: {is_a: TOPIC}
  MEMORY: {is_a: TOPIC}
  TV: {is_a: [TOPIC, HOBBY]}
  RADIO: {is_a: [TV, MUSIC], description: "The radio: broadcasts, and mostly music."}
  FRIEND: {is_a: TOPIC}
  PET: {is_a: TOPIC}
  MUSIC: {is_a: [TOPIC, HOBBY]}
  SONG: {is_a: MUSIC}
  DANCE: {is_a: [MUSIC, SKILL], description: "Dancing: music, and a skill (\"can you dance?\")."}
  INSTRUMENT: {is_a: [MUSIC, SKILL], description: "A musical instrument: playing one is a skill."}
  STORY: {is_a: TOPIC}
  JOKE: {is_a: TOPIC}
  GAME: {is_a: [TOPIC, HOBBY]}
  NAME: {is_a: TOPIC}
  TIME: {is_a: TOPIC}
  DATE: {is_a: TIME}
  BED: {is_a: SLEEP}
  HOME: {is_a: TOPIC}
  QUIET: {is_a: TOPIC}
  NOISE: {is_a: TOPIC}
  ROBOT: {is_a: TOPIC}
  THING: {is_a: TOPIC, description: "Everyday objects."}
  WARM-CLOTHES: {is_a: THING, description: "A shawl, a jumper: wanting one presupposes feeling cold."}
  BODY-PART: {description: "Parts of a person's body (the robot's are POSITIONs)."}
  # -- the 81 speech intentions ---------------------------------------------------------------
  INTENTION: {description: "A speech intention: what an utterance means to do (81 bundled)."}
  ANSWER-INTENTION: {is_a: INTENTION}
  BODILY-STATE-INTENTION: {is_a: INTENTION}
  FEELING-INTENTION: {is_a: INTENTION}
  SOCIAL-INTENTION: {is_a: INTENTION}
  ROBOT-INTENTION: {is_a: INTENTION, description: "Requests and questions to the robot."}
  PREFERENCE-INTENTION: {is_a: INTENTION}
  TOPIC-INTENTION: {is_a: INTENTION}
  ANSWER-YES: {is_a: ANSWER-INTENTION, description: "A plain affirmative answer."}
  ANSWER-NO: {is_a: ANSWER-INTENTION, description: "A plain negative answer."}
  ANSWER-MAYBE: {is_a: ANSWER-INTENTION, description: "Neither yes nor no."}
  ANSWER-ACCEPT: {is_a: ANSWER-INTENTION, description: "Agreeing to do what the robot asked."}
  ANSWER-REFUSE: {is_a: ANSWER-INTENTION, description: "Refusing to do what the robot asked."}
  ASK-REPEAT: {is_a: ANSWER-INTENTION, description: "Asking the robot to say it again."}
  ANSWER-NONE: {is_a: ANSWER-INTENTION, description: "Declining to answer."}
  ANSWER-AGREE: {is_a: ANSWER-INTENTION, description: "Agreeing with what the robot said."}
  ANSWER-DISAGREE: {is_a: ANSWER-INTENTION, description: "Disagreeing with what the robot said."}
  ANSWER-LATER: {is_a: ANSWER-INTENTION, description: "Putting the robot off until later."}
  STATE-COLD: {is_a: BODILY-STATE-INTENTION, description: "Feeling cold (the answer Example 3.1 expects)."}
  STATE-HOT: {is_a: BODILY-STATE-INTENTION, description: "Feeling hot, the contrast of cold."}
  STATE-TIRED: {is_a: BODILY-STATE-INTENTION, description: "Being tired."}
  STATE-HUNGRY: {is_a: BODILY-STATE-INTENTION, description: "Being hungry."}
  STATE-THIRSTY: {is_a: BODILY-STATE-INTENTION, description: "Being thirsty."}
  STATE-SLEEPY: {is_a: BODILY-STATE-INTENTION, description: "Being sleepy."}
  STATE-PAIN: {is_a: BODILY-STATE-INTENTION, description: "Being in pain somewhere."}
  STATE-HEADACHE: {is_a: BODILY-STATE-INTENTION, description: "Having a headache."}
  STATE-ILL: {is_a: BODILY-STATE-INTENTION, description: "Feeling ill."}
  STATE-FINE: {is_a: BODILY-STATE-INTENTION, description: "Feeling fine or well."}
  STATE-FULL: {is_a: BODILY-STATE-INTENTION, description: "Having eaten enough."}
  STATE-DIZZY: {is_a: BODILY-STATE-INTENTION, description: "Feeling dizzy."}
  STATE-TOILET: {is_a: BODILY-STATE-INTENTION, description: "Needing the toilet."}
  TOPIC-SLEEP: {is_a: BODILY-STATE-INTENTION, description: "How one slept."}
  FEELING-HAPPY: {is_a: FEELING-INTENTION, description: "Feeling happy."}
  FEELING-SAD: {is_a: FEELING-INTENTION, description: "Feeling sad."}
  FEELING-LONELY: {is_a: FEELING-INTENTION, description: "Feeling lonely."}
  FEELING-BORED: {is_a: FEELING-INTENTION, description: "Being bored."}
  FEELING-WORRIED: {is_a: FEELING-INTENTION, description: "Being worried or anxious."}
  FEELING-SCARED: {is_a: FEELING-INTENTION, description: "Being afraid."}
  FEELING-ANGRY: {is_a: FEELING-INTENTION, description: "Being angry."}
  FEELING-CALM: {is_a: FEELING-INTENTION, description: "Feeling calm and relaxed."}
  FEELING-EXCITED: {is_a: FEELING-INTENTION, description: "Being excited."}
  FEELING-SURPRISED: {is_a: FEELING-INTENTION, description: "Being surprised."}
  FEELING-EMBARRASSED: {is_a: FEELING-INTENTION, description: "Feeling embarrassed."}
  GREET-HELLO: {is_a: SOCIAL-INTENTION, description: "A greeting at any time of day."}
  GREET-MORNING: {is_a: SOCIAL-INTENTION, description: "A morning greeting."}
  GREET-AFTERNOON: {is_a: SOCIAL-INTENTION, description: "An afternoon greeting."}
  GREET-EVENING: {is_a: SOCIAL-INTENTION, description: "An evening greeting."}
  GREET-NIGHT: {is_a: SOCIAL-INTENTION, description: "Saying good night."}
  SOCIAL-FAREWELL: {is_a: SOCIAL-INTENTION, description: "Saying goodbye."}
  SOCIAL-THANKS: {is_a: SOCIAL-INTENTION, description: "Thanking the robot."}
  SOCIAL-APOLOGY: {is_a: SOCIAL-INTENTION, description: "Apologising."}
  SOCIAL-WELCOME: {is_a: SOCIAL-INTENTION, description: "Answering thanks."}
  SOCIAL-PRAISE: {is_a: SOCIAL-INTENTION, description: "Praising the robot."}
  SOCIAL-COMPLAINT: {is_a: SOCIAL-INTENTION, description: "Complaining about the robot."}
  SOCIAL-ARRIVE: {is_a: SOCIAL-INTENTION, description: "Coming home or arriving."}
  SOCIAL-LEAVE: {is_a: SOCIAL-INTENTION, description: "Going out or leaving."}
  SOCIAL-AFFECTION: {is_a: SOCIAL-INTENTION, description: "Telling the robot one likes it."}
  ASK-ROBOT-STATE: {is_a: ROBOT-INTENTION, description: "Asking how the robot is."}
  ASK-ROBOT-NAME: {is_a: ROBOT-INTENTION, description: "Asking the robot's name."}
  ASK-ROBOT-AGE: {is_a: ROBOT-INTENTION, description: "Asking the robot's age."}
  ASK-TIME: {is_a: ROBOT-INTENTION, description: "Asking the time."}
  ASK-DATE: {is_a: ROBOT-INTENTION, description: "Asking the day or date."}
  ASK-WEATHER: {is_a: ROBOT-INTENTION, description: "Asking about the weather."}
  ASK-ROBOT-LIKE: {is_a: ROBOT-INTENTION, description: "Asking what the robot likes."}
  ASK-ROBOT-DOING: {is_a: ROBOT-INTENTION, description: "Asking what the robot is doing."}
  REQUEST-SONG: {is_a: ROBOT-INTENTION, description: "Asking the robot to sing."}
  REQUEST-STORY: {is_a: ROBOT-INTENTION, description: "Asking for a story."}
  REQUEST-JOKE: {is_a: ROBOT-INTENTION, description: "Asking for a joke."}
  REQUEST-QUIET: {is_a: ROBOT-INTENTION, description: "Asking the robot to be quiet."}
  REQUEST-HELP: {is_a: ROBOT-INTENTION, description: "Asking for help."}
  REQUEST-CALL: {is_a: ROBOT-INTENTION, description: "Asking the robot to call someone."}
  REQUEST-PLAY: {is_a: ROBOT-INTENTION, description: "Asking to play a game."}
  REQUEST-MUSIC: {is_a: ROBOT-INTENTION, description: "Asking for music."}
  REQUEST-REMIND: {is_a: ROBOT-INTENTION, description: "Asking to be reminded."}
  REQUEST-TALK: {is_a: ROBOT-INTENTION, description: "Asking the robot to talk."}
  PREFERENCE-LIKE: {is_a: PREFERENCE-INTENTION, description: "Saying one likes something."}
  PREFERENCE-DISLIKE: {is_a: PREFERENCE-INTENTION, description: "Saying one dislikes something."}
  PREFERENCE-WANT: {is_a: PREFERENCE-INTENTION, description: "Wanting something."}
  TOPIC-FAMILY: {is_a: TOPIC-INTENTION, description: "Talking about family."}
  TOPIC-FOOD: {is_a: TOPIC-INTENTION, description: "Talking about food and meals."}
  TOPIC-WEATHER: {is_a: TOPIC-INTENTION, description: "Talking about the weather."}
  TOPIC-MONEY: {is_a: TOPIC-INTENTION, description: "Talking about money worries."}
  TOPIC-HEALTH: {is_a: TOPIC-INTENTION, description: "Talking about health and doctors."}
  TOPIC-MEMORY: {is_a: TOPIC-INTENTION, description: "Talking about memories."}
  TOPIC-OUTING: {is_a: TOPIC-INTENTION, description: "Talking about going out."}
  TOPIC-TV: {is_a: TOPIC-INTENTION, description: "Talking about television and films."}
  TOPIC-FRIEND: {is_a: TOPIC-INTENTION, description: "Talking about friends and neighbours."}
  TOPIC-PET: {is_a: TOPIC-INTENTION, description: "Talking about pets."}
  TOPIC-HOBBY: {is_a: TOPIC-INTENTION, description: "Talking about hobbies."}
  # -- meaning beside the grammar: markers and the relations relevance uses (docs/language.md) --
  BOUNDARY: {description: "Where an answer splits into parts that are read one by one."}
  SENTENCE-END: {is_a: BOUNDARY, description: "A full stop, question or exclamation mark."}
  QUESTION-MARK: {is_a: SENTENCE-END, description: "A question mark: the clause it ends asks, it does not answer."}
  CONTRAST: {is_a: BOUNDARY, description: "But, however: the later part answers."}
  CONCESSION: {is_a: CONTRAST, description: "Though, although, mind you: qualifies an explicit yes/no before it."}
  TIME-REFERENCE: {description: "When a clause is about."}
  PAST: {is_a: TIME-REFERENCE, description: "Yesterday, this morning, was: not an answer about now."}
  THIS-MORNING: {is_a: TIME-REFERENCE, description: "This morning: about now unless the verb is past."}
  PRESENT: {is_a: TIME-REFERENCE, description: "Now, today, at the moment: beats a past marker."}
  DEGREE: {description: "How much: a little, sometimes."}
  SOMEWHAT: {is_a: [DEGREE, AFFIRMATIVE], description: "A little, a bit: a weak yes on its own."}
  SOMETIMES: {is_a: [DEGREE, AFFIRMATIVE], description: "Sometimes, now and then: a weak yes on its own."}
  YES-DEGREE: {is_a: [DEGREE, AFFIRMATIVE], description: "Absolutely, definitely: a yes on its own."}
  USUAL-TIME: {description: "In the evenings, at night: when something happens, neither past nor present."}
  FOREIGN: {description: "A common word of another language: such answers are not understood, not read as English."}
  HEDGE: {description: "Probably, I reckon: lowers the confidence of what it stands in."}
  PERSON: {description: "People an answer can be about."}
  OTHER-PERSON: {is_a: PERSON, description: "He, she, they: a subject that is someone else."}
  THEY: {is_a: OTHER-PERSON, description: "They: other people, or the things a question asks about."}
  TASTY: {is_a: GOOD, description: "Delicious, tasty: good to eat."}
  NASTY: {is_a: BAD, description: "Disgusting, yuck: bad to eat or have."}
  NOBODY: {is_a: PERSON, description: "Nobody, no one: no company (a yes to feeling lonely)."}
  RHETORICAL-YES: {is_a: AFFIRMATIVE, description: "Why not? Who doesn't? A yes even as a question."}
  ACCEPTANCE: {is_a: AFFIRMATIVE, description: "Go on then, happy to, I don't mind: yes to a request."}
  EXCUSE: {description: "Busy, my hands are full: a polite no to a request."}
  TOO-TIRED: {is_a: [TIRED, EXCUSE], description: "Too tired (to do it): tired, and an excuse to a request."}
  TOO-SORE: {is_a: [PAIN, EXCUSE], description: "Too stiff or sore (to do it): pain, and an excuse."}
  TOO-ILL: {is_a: [ILL, EXCUSE], description: "Too poorly (to do it): ill, and an excuse."}
  KEEP-COMPANY: {is_a: [TALK, NEED-COMPANY], description: "Keep me company: a request to talk that presupposes loneliness."}
  BUSY-WITH: {description: "Activities that keep a person from doing what is asked."}
  BUSY-HOBBY: {is_a: [HOBBY, BUSY-WITH], description: "Knitting, washing up: doing it now, so busy."}
  COMFORT: {description: "Comfort states (fine, comfortable, lovely): no to a discomfort question."}
  ENERGY: {is_a: COMFORT, description: "Awake, rested, lively: not tired."}
  AWAKE: {is_a: ACTIVITY, description: "Just got up, woke up: not sleepy or tired."}
  COMPANY: {description: "Having people around: not lonely."}
  NEED: {description: "What a person asks for that presupposes a state: even asked as a question, it answers."}
  HEATER: {description: "The heating, a heater: wanting it is feeling cold; asking whether it is on presupposes nothing."}
  COOLER: {description: "A fan, air conditioning: wanting it is feeling hot; asking about it presupposes nothing."}
  NEED-WARMTH: {is_a: NEED, description: "Heating, a blanket, closing the window: presupposes feeling cold."}
  NEED-COOLING: {is_a: NEED, description: "A fan, opening the window: presupposes feeling hot."}
  NEED-REST: {is_a: [SLEEPY, NEED], description: "A nap, a lie down: presupposes being tired or sleepy."}
  NEED-COMPANY: {is_a: NEED, description: "Wanting someone to talk to: presupposes feeling lonely."}
  ATE: {is_a: EAT, description: "Having eaten: not hungry."}
  PREFER: {is_a: PREFERENCE, description: "Liking one thing more than another (not a yes to the other)."}
  FAVOURITE: {is_a: LIKE, description: "A favourite thing is liked."}
