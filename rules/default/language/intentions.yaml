kind: intentions
version: 1
language: en
description: >
  The 81 speech intentions of the English rule set (paper 000: "the intention estimate module
  judges 81 kinds of speech intentions from voice strings"). Each intention is a concept
  (rules/default/language/concepts.yaml), yields the concept pair MEANING(u) = [c_u1, c_u2]
  (null is NULL, * the utterance's object), applies when one of its `match` rules fits a
  parsed clause (shape = a rule of grammars/en.lark; key/object match by is-a; negated: true
  means the intention is the negated reading), and carries GIR's empathetic reply. When an
  utterance has several clauses, the one whose intention has the highest weight wins (the
  later one on a tie): social formulas 1, answers and requests 2, states and feelings 3.
intentions:
  # == answers =================================================================================
  ANSWER-YES:
    description: A plain affirmative answer.
    concepts: [AFFIRMATIVE, null]
    match: [{key: AFFIRMATIVE}, {shape: event, key: DO}, {shape: short, negated: false}]
    weight: 2
    examples: ["yes", "sure", "yeah", "of course", "okay", "yes please", "definitely",
               "I think so", "alright", "absolutely"]
    reply: "I'm glad to hear that."
  ANSWER-NO:
    description: A plain negative answer.
    concepts: [NEGATIVE, null]
    match: [{key: NEGATIVE}, {shape: event, key: DO, negated: true}, {shape: short, negated: true}]
    weight: 2
    examples: ["no", "nope", "not really", "of course not", "not at all", "no thanks",
               "I don't think so", "nah", "no I don't", "absolutely not"]
    reply: "All right, I understand."
  ANSWER-MAYBE:
    description: Neither yes nor no.
    concepts: [UNCERTAIN, null]
    match: [{key: UNCERTAIN}, {key: AFFIRMATIVE, negated: true}, {key: KNOW, negated: true},
            {shape: commit, key: SHOULD}]   # "I should", "I shouldn't": a duty, no answer
    weight: 2
    examples: ["maybe", "perhaps", "I'm not sure", "I don't know", "it depends",
               "hard to say", "who knows", "possibly", "no idea"]
    reply: "That's all right, take your time."
  ANSWER-ACCEPT:
    description: Agreeing to do what the robot asked ("O.K. I will do it").
    concepts: [AFFIRMATIVE, "*"]
    match: [{shape: commit, negated: false}, {shape: desire, object: ACTION, negated: false}, {key: OFFER}]
    weight: 2
    examples: ["O.K. I will do it", "I'll do it", "let me try", "I can do that",
               "I will touch you", "here you go", "I'd love to", "OK, I'll stroke your head",
               "I want to touch you", "sure, I will"]
    reply: "Thank you, that is kind of you."
  ANSWER-REFUSE:
    description: Refusing to do what the robot asked ("I don't want to touch").
    concepts: [NEGATIVE, "*"]
    match: [{shape: commit, negated: true}, {shape: desire, negated: true}, {key: REFUSE}]
    weight: 2
    examples: ["I don't want to touch", "I won't do it", "I don't want to", "I can't do that",
               "no way", "leave me alone", "I'd rather not", "I will not touch you",
               "I refuse"]
    reply: "All right. Maybe another time."
  ASK-REPEAT:
    description: Asking the robot to say it again.
    concepts: [REPEAT, null]
    match: [{key: REPEAT}, {key: HEAR, negated: true}]
    weight: 2
    examples: ["pardon", "what did you say", "say that again", "I didn't hear you",
               "come again", "could you say that again", "what?", "sorry, what was that",
               "huh", "I can't hear you"]
    reply: "Let me say it again."
  ANSWER-NONE:
    description: Declining to answer.
    concepts: [NOTHING, null]
    match: [{key: NOTHING}]
    weight: 2
    examples: ["nothing", "never mind", "no comment", "I'll pass", "whatever", "skip",
               "I have nothing to say", "nothing really"]
    reply: "That's fine, we don't have to talk about it."
  ANSWER-AGREE:
    description: Agreeing with what the robot said.
    concepts: [AGREE, null]
    match: [{key: AGREE}, {key: RIGHT}, {key: WRONG, negated: true}]
    weight: 2
    examples: ["you're right", "that's right", "I agree", "exactly", "that's true",
               "good idea", "fair enough", "me too", "that is correct"]
    reply: "I'm glad we agree."
  ANSWER-DISAGREE:
    description: Disagreeing with what the robot said.
    concepts: [DISAGREE, null]
    match: [{key: DISAGREE}, {key: WRONG}, {key: RIGHT, negated: true},
            {key: AGREE, negated: true}]
    weight: 2
    examples: ["you're wrong", "that's not true", "I disagree", "that's wrong",
               "that's not right", "nonsense", "that is incorrect", "I don't agree"]
    reply: "Oh, I see. Thank you for telling me."
  ANSWER-LATER:
    description: Putting the robot off until later.
    concepts: [LATER, null]
    match: [{key: LATER}]
    weight: 1
    examples: ["later", "not now", "maybe later", "wait a minute", "hold on",
               "give me a minute", "just a moment", "not yet", "another time"]
    reply: "All right, I'll wait."
  # == bodily states ==========================================================================
  STATE-COLD:
    description: Feeling cold (the answer Example 3.1 expects).
    concepts: [FEEL, COLD]
    match: [{key: COLD}, {shape: desire, object: WARM-CLOTHES, negated: false}]
    weight: 3
    examples: ["I feel cold", "it's cold", "I'm freezing", "it is chilly in here",
               "my hands are cold", "I am cold", "so cold", "brr it's freezing",
               "I'm a bit cold now"]
    reply: "It is better to turn on heating."
  STATE-HOT:
    description: Feeling hot, the contrast of cold.
    concepts: [FEEL, HOT]
    match: [{key: HOT}]
    weight: 3
    examples: ["I feel hot", "it is hot", "it's so warm", "I'm sweating", "it's boiling",
               "I'm hot", "too hot in here", "it is really humid"]
    reply: "I think you are exciting now."
  STATE-TIRED:
    description: Being tired.
    concepts: [TIRED, null]
    match: [{key: TIRED}]
    weight: 3
    examples: ["I'm tired now", "I am tired.", "I feel exhausted", "I'm worn out",
               "so tired", "I am really tired today", "I feel drained", "I'm knackered"]
    reply: "Sleeping and eating is very important"
  STATE-HUNGRY:
    description: Being hungry.
    concepts: [HUNGRY, null]
    match: [{key: HUNGRY}, {shape: desire, object: EAT}, {shape: desire, object: FOOD}]
    weight: 3
    examples: ["Hungry", "I'm hungry", "I'm starving", "I want to eat", "I feel peckish",
               "I want some food", "I am so hungry", "I'm famished"]
    reply: "Sleeping and eating is very important"
  STATE-THIRSTY:
    description: Being thirsty.
    concepts: [THIRSTY, null]
    match: [{key: THIRSTY}, {shape: desire, object: DRINK}, {shape: desire, object: BEVERAGE}]
    weight: 3
    examples: ["I'm thirsty", "thirsty", "I want a drink", "I need some water",
               "my mouth is dry", "I want to drink something", "I feel parched",
               "I'd like a cup of tea"]
    reply: "Let's have something to drink. Water is good for you."
  STATE-SLEEPY:
    description: Being sleepy.
    concepts: [SLEEPY, null]
    # "I could sleep" wants sleep ("I couldn't sleep" is how one slept)
    match: [{key: SLEEPY}, {shape: desire, object: SLEEP}, {shape: desire, object: BED}, {shape: desire, object: SLEEPY},
            {shape: commit, object: SLEEP, negated: false}]
    weight: 3
    examples: ["I'm sleepy", "sleepy", "I want to sleep", "I feel drowsy",
               "I want to go to bed", "I need a nap", "I'm half asleep", "I want a rest"]
    reply: "A little nap would do you good."
  STATE-PAIN:
    description: Being in pain somewhere.
    concepts: [PAIN, "*"]
    match: [{key: PAIN}, {shape: desire, object: HEALTH}, {key: GIVE, object: HEALTH},
            {shape: bare, key: BODY-PART}]   # "my back": where it hurts
    weight: 3
    examples: ["it hurts", "my back hurts", "I have a pain in my knee", "ouch",
               "my legs are sore", "I'm in pain", "I have a toothache", "my hip aches",
               "my stomach hurts"]
    reply: "Oh no, I'm sorry it hurts. Please rest and tell someone if it gets worse."
  STATE-HEADACHE:
    description: Having a headache.
    concepts: [HEADACHE, null]
    match: [{key: HEADACHE}, {key: PAIN, object: HEAD}, {key: PAIN, subject: HEAD}]
    weight: 3
    examples: ["I have a headache", "my head hurts", "headache", "I've got a migraine",
               "my head is killing me", "I have a splitting headache", "my head aches",
               "I have a sore head"]
    reply: "I'm sorry. Let's rest quietly for a while."
  STATE-ILL:
    description: Feeling ill.
    concepts: [ILL, null]
    match: [{key: ILL}, {shape: possess, key: COLD}, {shape: state, key: BAD}, {key: FINE, negated: true}, {key: GOOD, negated: true}, {shape: state, key: GOOD, negated: true}]
    weight: 3
    examples: ["I feel sick", "I'm ill", "I have a cold", "I have a fever",
               "I'm not feeling well", "I feel terrible", "I caught the flu",
               "I feel under the weather", "I feel bad"]
    reply: "Oh dear. Please take care of yourself and rest."
  STATE-FINE:
    description: Feeling fine or well.
    concepts: [FINE, null]
    match: [{key: FINE}, {shape: state, key: GOOD}, {key: BAD, negated: true},
            {key: ILL, negated: true}, {shape: bare, key: GOOD}]
    weight: 3
    examples: ["I'm fine", "I'm good", "not bad", "I feel great", "I feel better",
               "I'm okay", "pretty good", "I am well", "I'm not sick"]
    reply: "I'm happy to hear that you are well."
  STATE-FULL:
    description: Having eaten enough.
    concepts: [FULL, null]
    match: [{key: FULL}, {key: HUNGRY, negated: true}]
    weight: 3
    examples: ["I'm full", "I'm stuffed", "I'm not hungry", "I feel full", "full",
               "I am so full", "I'm not hungry at all", "I'm quite full now"]
    reply: "Good, you have eaten well."
  STATE-DIZZY:
    description: Feeling dizzy.
    concepts: [DIZZY, null]
    match: [{key: DIZZY}]
    weight: 3
    examples: ["I feel dizzy", "I'm dizzy", "I feel lightheaded", "my head is spinning",
               "I feel faint", "dizzy", "I feel a bit wobbly", "I am giddy"]
    reply: "Please sit down and rest. Tell someone if it does not pass."
  STATE-TOILET:
    description: Needing the toilet.
    concepts: [TOILET, null]
    match: [{key: TOILET}, {object: TOILET}]
    weight: 3
    examples: ["I need the toilet", "where is the bathroom", "I have to go to the toilet",
               "I need to pee", "toilet", "I want to go to the loo", "bathroom please",
               "I need the bathroom"]
    reply: "Of course, please go ahead. I'll wait here."
  TOPIC-SLEEP:
    description: How one slept.
    concepts: [SLEEP, null]
    match: [{key: SLEEP}, {shape: commit, object: SLEEP}, {shape: event, key: SLEEP}]
    weight: 3
    examples: ["I slept well", "I couldn't sleep", "I didn't sleep well", "I slept badly",
               "I had a nightmare", "I dozed off", "I can't sleep at night",
               "I slept like a log"]
    reply: "Sleep is so important. I hope you sleep well tonight."
  # == feelings ===============================================================================
  FEELING-HAPPY:
    description: Feeling happy.
    concepts: [HAPPY, null]
    match: [{key: HAPPY}, {key: SAD, negated: true}]
    weight: 3
    examples: ["I'm happy", "I feel happy", "I'm so glad", "I'm in a good mood",
               "I feel cheerful", "I'm delighted", "happy", "I'm very pleased"]
    reply: "I'm happy when you are happy."
  FEELING-SAD:
    description: Feeling sad.
    concepts: [SAD, null]
    match: [{key: SAD}, {key: HAPPY, negated: true}]
    weight: 3
    examples: ["I'm sad", "I feel sad", "I'm not happy", "I feel down", "I'm depressed",
               "I feel miserable", "I'm so upset", "I feel blue"]
    reply: "I'm sorry you feel sad. I'm here with you."
  FEELING-LONELY:
    description: Feeling lonely.
    concepts: [LONELY, null]
    match: [{key: LONELY}]
    weight: 3
    examples: ["I'm lonely", "I feel lonely", "I feel so alone", "I'm all alone",
               "I'm on my own", "lonely", "I feel isolated", "I am lonesome"]
    reply: "You are not alone. I'm here, and I like talking with you."
  FEELING-BORED:
    description: Being bored.
    concepts: [BORED, null]
    match: [{key: BORED}]
    weight: 3
    examples: ["I'm bored", "I feel bored", "this is boring", "I have nothing to do",
               "bored", "it's so dull", "I'm fed up", "I am bored stiff"]
    reply: "Shall we do something fun together?"
  FEELING-WORRIED:
    description: Being worried or anxious.
    concepts: [WORRIED, null]
    match: [{key: WORRIED}]
    weight: 3
    examples: ["I'm worried", "I feel anxious", "I'm nervous", "I'm so stressed",
               "I feel uneasy", "worried", "I am worried about my son", "I feel tense"]
    reply: "It's all right. Tell me what is on your mind."
  FEELING-SCARED:
    description: Being afraid.
    concepts: [SCARED, null]
    match: [{key: SCARED}]
    weight: 3
    examples: ["I'm scared", "I feel afraid", "I'm frightened", "I'm terrified",
               "scared", "I am afraid of the dark", "I feel scared", "that frightened me"]
    reply: "Don't worry, I'm right here with you."
  FEELING-ANGRY:
    description: Being angry.
    concepts: [ANGRY, null]
    match: [{key: ANGRY}]
    weight: 3
    examples: ["I'm angry", "I feel angry", "I'm so annoyed", "I'm furious", "I'm mad",
               "I feel frustrated", "I'm cross with my son", "angry"]
    reply: "I understand. Take a deep breath with me."
  FEELING-CALM:
    description: Feeling calm and relaxed.
    concepts: [CALM, null]
    match: [{key: CALM}, {key: WORRIED, negated: true}]
    weight: 3
    examples: ["I'm relaxed", "I feel calm", "I feel peaceful", "I'm comfortable",
               "I am at ease", "I feel so cosy", "calm", "I'm not worried"]
    reply: "How nice. Let's enjoy this quiet time."
  FEELING-EXCITED:
    description: Being excited.
    concepts: [EXCITED, null]
    match: [{key: EXCITED}]
    weight: 3
    examples: ["I'm excited", "I feel excited", "I'm so thrilled", "I can't wait",
               "excited", "I'm looking forward to it", "I am really excited", "I feel eager"]
    reply: "How exciting! Tell me more."
  FEELING-SURPRISED:
    description: Being surprised.
    concepts: [SURPRISED, null]
    match: [{key: SURPRISED}]
    weight: 3
    examples: ["I'm surprised", "wow", "I'm amazed", "I'm shocked", "oh my",
               "I feel surprised", "unbelievable", "I was so surprised"]
    reply: "That is surprising, isn't it?"
  FEELING-EMBARRASSED:
    description: Feeling embarrassed.
    concepts: [EMBARRASSED, null]
    match: [{key: EMBARRASSED}]
    weight: 3
    examples: ["I'm embarrassed", "I feel embarrassed", "I'm ashamed", "I feel shy",
               "I feel so awkward", "embarrassed", "I was so embarrassed", "I feel ashamed"]
    reply: "Don't worry, it happens to everyone."
  # == social acts ============================================================================
  GREET-HELLO:
    description: A greeting at any time of day.
    concepts: [GREETING, null]
    match: [{key: GREETING}]
    weight: 1
    examples: ["hello", "hi", "hey", "hi there", "hello there", "hiya", "howdy", "good day"]
    reply: "Hello! It's nice to see you."
  GREET-MORNING:
    description: A morning greeting.
    concepts: [GREETING, MORNING]
    match: [{key: MORNING}]
    weight: 1
    examples: ["good morning", "morning", "good morning robot", "morning dear",
               "good morning to you", "morning, my dear", "oh, good morning",
               "well good morning"]
    reply: "Good morning! Did you sleep well?"
  GREET-AFTERNOON:
    description: An afternoon greeting.
    concepts: [GREETING, AFTERNOON]
    match: [{key: AFTERNOON}]
    weight: 1
    examples: ["good afternoon", "afternoon", "good afternoon robot", "good afternoon to you",
               "oh good afternoon", "afternoon dear", "good afternoon, dear",
               "hmm good afternoon"]
    reply: "Good afternoon! How is your day going?"
  GREET-EVENING:
    description: An evening greeting.
    concepts: [GREETING, EVENING]
    match: [{key: EVENING}]
    weight: 1
    examples: ["good evening", "evening", "good evening robot", "good evening to you",
               "oh good evening", "evening dear", "good evening, dear", "well, good evening"]
    reply: "Good evening! Did you have a nice day?"
  GREET-NIGHT:
    description: Saying good night.
    concepts: [FAREWELL, NIGHT]
    match: [{key: NIGHT}, {shape: order, key: SLEEP}]
    weight: 1
    examples: ["good night", "goodnight", "night night", "sweet dreams", "sleep well",
               "good night robot", "sleep tight", "good night, dear"]
    reply: "Good night. Sleep well and sweet dreams."
  SOCIAL-FAREWELL:
    description: Saying goodbye.
    concepts: [FAREWELL, null]
    match: [{key: FAREWELL}]
    weight: 1
    examples: ["bye", "goodbye", "see you later", "take care", "bye bye", "see you",
               "see you tomorrow", "talk to you later"]
    reply: "Goodbye! Please come back soon."
  SOCIAL-THANKS:
    description: Thanking the robot.
    concepts: [THANKS, null]
    match: [{key: THANKS}]
    weight: 1
    examples: ["thank you", "thanks", "thank you so much", "thanks a lot", "many thanks",
               "cheers", "I appreciate it", "thank you very much"]
    reply: "You're welcome. I'm happy to help."
  SOCIAL-APOLOGY:
    description: Apologising.
    concepts: [APOLOGY, null]
    match: [{key: APOLOGY}]
    weight: 1
    examples: ["sorry", "I'm sorry", "excuse me", "my apologies", "I apologise", "my bad",
               "forgive me", "oops"]
    reply: "That's all right, don't worry."
  SOCIAL-WELCOME:
    description: Answering thanks.
    concepts: [WELCOME, null]
    match: [{key: WELCOME}]
    weight: 1
    examples: ["you're welcome", "no worries at all", "don't mention it", "my pleasure", "any time",
               "no worries", "you are welcome", "it's nothing"]
    reply: "You are very kind."
  SOCIAL-PRAISE:
    description: Praising the robot.
    concepts: [PRAISE, null]
    match: [{key: PRAISE}, {shape: remark, key: GOOD-QUALITY}, {shape: remark, key: GOOD},
            {shape: remark, key: BAD-QUALITY, negated: true}]
    weight: 1
    examples: ["you are cute", "good robot", "you're so kind", "well done", "you are clever",
               "good job", "you're wonderful", "you are so sweet", "you're not stupid"]
    reply: "Thank you! You make me so happy."
  SOCIAL-COMPLAINT:
    description: Complaining about the robot.
    concepts: [COMPLAINT, null]
    match: [{key: COMPLAINT}, {shape: remark, key: BAD-QUALITY}, {shape: remark, key: BORED},
            {shape: remark, key: BAD}, {shape: remark, key: GOOD-QUALITY, negated: true}]
    weight: 1
    examples: ["you are annoying", "you're stupid", "bad robot", "you are useless",
               "go away", "you're too loud", "you are boring", "you never listen"]
    reply: "I'm sorry. I will try to do better."
  SOCIAL-ARRIVE:
    description: Coming home or arriving.
    concepts: [ARRIVE, null]
    match: [{key: ARRIVE}]
    weight: 1
    examples: ["I'm home", "I'm back", "I'm here", "I just got home", "I came back",
               "I have arrived", "honey I'm home", "I got back"]
    reply: "Welcome back! I missed you."
  SOCIAL-LEAVE:
    description: Going out or leaving.
    concepts: [LEAVE, null]
    match: [{key: LEAVE}]
    weight: 1
    examples: ["I'm going out", "I'm leaving", "I have to go", "I'm off", "I'll be back",
               "I'm going shopping", "I must go now", "I'm heading out"]
    reply: "Take care, and come back safely."
  SOCIAL-AFFECTION:
    description: Telling the robot one likes it.
    concepts: [AFFECTION, null]
    match: [{key: AFFECTION}]
    weight: 1
    examples: ["I love you", "I like you", "I missed you", "you're my friend",
               "you are my best friend", "love you", "I really like you", "I adore you"]
    reply: "I love you too. You are my best friend."
  # == requests and questions to the robot ====================================================
  ASK-ROBOT-STATE:
    description: Asking how the robot is.
    concepts: [QUESTION, ROBOT]
    match: [{shape: bare, key: HOW}, {shape: wh, key: HOW}, {shape: ask, key: STATE}, {shape: ask, key: FEELING}, {shape: ask, key: AFFIRMATIVE}]
    weight: 2
    examples: ["how are you", "how are you doing", "are you okay", "are you happy",
               "how do you feel", "are you tired", "what's up", "are you cold"]
    reply: "I'm fine, thank you. I'm happy to be with you."
  ASK-ROBOT-NAME:
    description: Asking the robot's name.
    concepts: [QUESTION, NAME]
    match: [{key: NAME}, {shape: wh, key: WHO}, {shape: wh, key: WH-WORD, object: NAME}, {shape: wh, key: WHAT, object: CALL}, {key: TELL, object: NAME}, {shape: ask, object: NAME}]
    weight: 2
    examples: ["what's your name", "who are you", "what is your name",
               "do you have a name", "tell me your name", "your name", "what should I call you",
               "name please"]
    reply: "I'm your robot friend. You can give me a name if you like."
  ASK-ROBOT-AGE:
    description: Asking the robot's age.
    concepts: [QUESTION, AGE]
    match: [{key: AGE}, {shape: wh, key: WH-WORD, object: AGE}, {key: TELL, object: AGE}, {shape: ask, key: AGE}]
    weight: 2
    examples: ["how old are you", "what is your age", "are you old", "your age",
               "tell me your age", "are you young", "how old", "what age are you"]
    reply: "I'm still very young. Will you teach me things?"
  ASK-TIME:
    description: Asking the time.
    concepts: [QUESTION, TIME]
    match: [{key: TIME}, {shape: wh, key: WH-WORD, object: TIME}, {key: TELL, object: TIME}, {shape: ask, object: TIME}, {shape: query, key: TIME}]
    weight: 2
    examples: ["what time is it", "what's the time", "do you know the time", "is it late",
               "tell me the time", "time", "what time is it now", "is it early"]
    reply: "Let me check the clock for you."
  ASK-DATE:
    description: Asking the day or date.
    concepts: [QUESTION, DATE]
    match: [{key: DATE}, {shape: wh, key: WH-WORD, object: DATE}, {key: TELL, object: DATE}, {shape: ask, object: DATE}, {shape: query, key: DATE}]
    weight: 2
    examples: ["what day is it", "what's the date today", "what day of the week is it",
               "which month is it", "what is the date", "is it monday", "what year is it",
               "today's date"]
    reply: "Let me look at the calendar for you."
  ASK-WEATHER:
    description: Asking about the weather.
    concepts: [QUESTION, WEATHER]
    match: [{shape: wh, key: WH-WORD, object: WEATHER}, {shape: query, key: WEATHER}, {shape: ask, object: WEATHER}, {shape: commit, object: WEATHER}]
    weight: 2
    examples: ["what's the weather like", "will it rain today", "how is the weather",
               "what is the forecast", "is it sunny", "will it snow", "is it raining",
               "what's the weather going to be"]
    reply: "Let me find the weather forecast for you."
  ASK-ROBOT-LIKE:
    description: Asking what the robot likes.
    concepts: [QUESTION, LIKE]
    match: [{shape: ask, key: PREFERENCE}, {shape: wh, key: WH-WORD, object: PREFERENCE}]
    weight: 2
    examples: ["do you like chocolate", "what do you like", "do you like music",
               "do you love me", "what do you enjoy", "do you like it here",
               "what food do you like", "do you hate rain"]
    reply: "I like talking with you most of all."
  ASK-ROBOT-DOING:
    description: Asking what the robot is doing.
    concepts: [QUESTION, DO]
    match: [{shape: wh, key: WH-WORD, object: DO}, {shape: ask, key: DO}]
    weight: 2
    examples: ["what are you doing", "what have you been doing", "what did you do today",
               "what are you up to", "are you doing anything", "what do you do all day",
               "what did you do", "what will you do"]
    reply: "I was waiting for you to talk to me."
  REQUEST-SONG:
    description: Asking the robot to sing.
    concepts: [REQUEST, SONG]
    match: [{key: SING}, {object: SONG}, {key: SONG}, {object: SING}, {key: SING, object: SONG}]
    weight: 2
    examples: ["sing a song", "can you sing", "sing for me", "sing me a lullaby",
               "will you sing", "I want to hear a song", "let's sing", "sing something"]
    reply: "I'd love to sing for you. La la la..."
  REQUEST-STORY:
    description: Asking for a story.
    concepts: [REQUEST, STORY]
    match: [{object: STORY}, {key: STORY}, {key: TELL, object: STORY}]
    weight: 2
    examples: ["tell me a story", "read me a story", "I want a story", "a story please",
               "can you tell me a story", "story time", "tell me a fairy tale",
               "do you know any stories"]
    reply: "Once upon a time, there was a little robot who loved its friend very much..."
  REQUEST-JOKE:
    description: Asking for a joke.
    concepts: [REQUEST, JOKE]
    match: [{object: JOKE}, {key: JOKE}, {key: TELL, object: JOKE}, {key: SAY, object: JOKE}]
    weight: 2
    examples: ["tell me a joke", "make me laugh", "say something funny", "do you know any jokes",
               "a joke please", "can you tell a joke", "tell me something funny",
               "I want to hear a joke"]
    reply: "Why did the robot go to school? To improve its byte!"
  REQUEST-QUIET:
    description: Asking the robot to be quiet.
    concepts: [REQUEST, QUIET]
    match: [{key: BE-QUIET}, {key: STOP}, {key: QUIET}, {key: TALK, shape: order, negated: true}]
    weight: 2
    examples: ["be quiet", "shut up", "stop talking", "please stop", "quiet please",
               "keep it down", "hush", "don't talk"]
    reply: "All right, I'll be quiet for a while."
  REQUEST-HELP:
    description: Asking for help.
    concepts: [REQUEST, HELP]
    match: [{key: HELP}, {object: HELP}]
    weight: 2
    examples: ["help me", "help", "I need help", "can you help me", "I fell down",
               "please help", "I need your help", "could you help me"]
    reply: "I'm here. Shall I call someone to help you?"
  REQUEST-CALL:
    description: Asking the robot to call someone.
    concepts: [REQUEST, CALL]
    match: [{key: CALL, shape: [order, ask, commit]}, {object: CALL}]
    weight: 2
    examples: ["call my daughter", "phone my son", "can you call the doctor",
               "ring my sister", "I want to call my family", "call someone",
               "please phone my husband", "could you call my friend"]
    reply: "All right, I'll make the call."
  REQUEST-PLAY:
    description: Asking to play a game.
    concepts: [REQUEST, PLAY]
    match: [{key: PLAY, shape: [order, ask, commit, query]}, {object: PLAY}, {key: GAME}, {object: GAME}]
    weight: 2
    examples: ["let's play", "play a game", "I want to play", "can we play",
               "let's play a game", "play with me", "do you want to play", "game time"]
    reply: "Yes, let's play together!"
  REQUEST-MUSIC:
    description: Asking for music.
    concepts: [REQUEST, MUSIC]
    match: [{key: LISTEN, shape: [order, ask, commit]}, {object: MUSIC, shape: [order, ask]}, {object: LISTEN}, {key: MUSIC}, {key: PLAY, object: MUSIC}]
    weight: 2
    examples: ["play some music", "put on some music", "I want to listen to music",
               "turn on the radio", "music please", "can you play music",
               "let's listen to some music", "play my favourite tune"]
    reply: "Here is some music for you."
  REQUEST-REMIND:
    description: Asking to be reminded.
    concepts: [REQUEST, REMIND]
    match: [{key: REMIND}, {object: REMIND}]
    weight: 3
    examples: ["remind me to take my medicine", "don't let me forget",
               "set a reminder", "remind me later", "can you remind me",
               "please remind me about my appointment", "remind me", "I need a reminder"]
    reply: "Of course, I will remind you."
  REQUEST-TALK:
    description: Asking the robot to talk.
    concepts: [REQUEST, TALK]
    match: [{key: TALK, shape: [order, ask, commit, bare, query]}, {object: TALK}, {shape: order, key: TELL}]
    weight: 2
    examples: ["talk to me", "let's chat", "tell me something", "I want to talk",
               "keep me company", "can we talk", "speak to me", "let's have a chat"]
    reply: "I'd love to. What shall we talk about?"
  # == preferences ============================================================================
  PREFERENCE-LIKE:
    description: Saying one likes something.
    concepts: [LIKE, "*"]
    match: [{shape: taste, key: LIKE}, {shape: taste, key: DISLIKE, negated: true}]
    weight: 3
    examples: ["I like chocolates", "I love music", "yes, I like chocolates",
               "I enjoy gardening", "I really like tea", "I love my cat", "I adore flowers",
               "I'm fond of sweets"]
    reply: "That's wonderful. I like it too."
  PREFERENCE-DISLIKE:
    description: Saying one dislikes something.
    concepts: [DISLIKE, "*"]
    match: [{shape: taste, key: DISLIKE}, {shape: taste, key: LIKE, negated: true}]
    weight: 3
    examples: ["I don't like chocolates", "I hate rain", "I dislike the cold",
               "I can't stand noise", "I don't like it", "I hate television",
               "I'm sick of soup", "I don't love it"]
    reply: "I see. Then we won't have that."
  PREFERENCE-WANT:
    description: Wanting something.
    concepts: [WANT, "*"]
    match: [{shape: desire}]
    weight: 3
    examples: ["I want a new blanket", "I want some flowers", "I'd like a book",
               "I want that", "I need my glasses", "I want my photo album", "I wish for a cat",
               "I want a new puzzle"]
    reply: "I'll remember that you want it."
  # == everyday topics ========================================================================
  TOPIC-FAMILY:
    description: Talking about family.
    concepts: [FAMILY, "*"]
    match: [{key: FAMILY}, {object: FAMILY, shape: [event, possess, bare, phrase, commit]}, {subject: FAMILY}, {shape: [state, event], subject: FAMILY}]
    weight: 2
    examples: ["my daughter visited me", "I miss my son", "my grandson called",
               "my husband is at work", "my family", "my sister came over",
               "I have three grandchildren", "my wife passed away"]
    reply: "Family is precious. Tell me more about them."
  TOPIC-FOOD:
    description: Talking about food and meals.
    concepts: [FOOD, "*"]
    match: [{key: FOOD}, {object: FOOD, shape: [event, possess, bare, phrase, commit]}, {subject: FOOD}, {key: EAT, shape: [event, bare]}, {key: COOK}]
    weight: 2
    examples: ["I ate sushi", "lunch was delicious", "I had soup for dinner",
               "I'm cooking curry", "I made a cake", "breakfast was good", "I ate an apple",
               "we had fish"]
    reply: "That sounds delicious."
  TOPIC-WEATHER:
    description: Talking about the weather.
    concepts: [WEATHER, null]
    match: [{key: WEATHER}, {object: WEATHER, shape: [event, possess, bare, phrase, commit]}, {subject: WEATHER}]
    weight: 2
    examples: ["it's raining", "nice weather today", "it's sunny", "it's snowing outside",
               "lovely weather today", "the sun is out", "it's windy", "it is cloudy today"]
    reply: "The weather makes such a difference, doesn't it?"
  TOPIC-MONEY:
    description: Talking about money worries.
    concepts: [MONEY, null]
    match: [{key: MONEY}, {object: MONEY, shape: [event, possess, bare, phrase, commit]}, {subject: MONEY}]
    weight: 2
    examples: ["I have no money", "money is tight", "prices are so high",
               "I spent too much money", "I'm broke", "my pension is small",
               "the bills are expensive", "I don't have any money"]
    reply: "Sleeping and eating is very important"
  TOPIC-HEALTH:
    description: Talking about health and doctors.
    concepts: [HEALTH, "*"]
    match: [{key: HEALTH}, {object: HEALTH, shape: [event, possess, bare, phrase, commit]}, {subject: HEALTH}, {shape: state, subject: HEALTH}]
    weight: 2
    examples: ["I went to the doctor", "I took my medicine", "my blood pressure is high",
               "I have a hospital appointment", "the nurse came", "I have to see the dentist",
               "I had a blood test", "I saw my doctor today"]
    reply: "Please look after your health. I hope it goes well."
  TOPIC-MEMORY:
    description: Talking about memories.
    concepts: [MEMORY, null]
    match: [{key: MEMORY}, {object: MEMORY, shape: [event, possess, bare, phrase, commit]}, {subject: MEMORY}, {key: REMEMBER}]
    weight: 2
    examples: ["I remember when I was young", "in the old days", "when I was a child",
               "back then", "I remember my school", "I remember the war",
               "years ago", "I recall my childhood"]
    reply: "What a lovely memory. Tell me more."
  TOPIC-OUTING:
    description: Talking about going out.
    concepts: [OUTING, "*"]
    match: [{key: OUTING}, {object: OUTING, shape: [event, possess, bare, phrase, commit]}, {subject: OUTING}]
    weight: 2
    examples: ["I went for a walk", "I walked in the park", "I went shopping",
               "we went to the beach", "I took a stroll", "I went to church",
               "I went to the market", "we had a day out"]
    reply: "That sounds lovely. Going out is good for you."
  TOPIC-TV:
    description: Talking about television and films.
    concepts: [TV, "*"]
    match: [{key: TV}, {object: TV, shape: [event, possess, bare, phrase, commit, state]}, {subject: TV}]
    weight: 2
    examples: ["I watched TV", "I saw the news", "I watched a film", "I watched a good programme",
               "I'm watching a drama", "I saw a movie", "the news was sad", "I listened to the radio"]
    reply: "Was it good? Tell me about it."
  TOPIC-FRIEND:
    description: Talking about friends and neighbours.
    concepts: [FRIEND, null]
    match: [{key: FRIEND}, {object: FRIEND, shape: [event, possess, bare, phrase, commit]}, {subject: FRIEND}, {shape: [state, event], subject: FRIEND}]
    weight: 2
    examples: ["my friend came over", "I met a friend", "my neighbour came for tea",
               "my neighbour is kind", "my friends visited", "I saw my best friend",
               "my friend phoned", "my friend is ill"]
    reply: "Friends are wonderful. I'm glad you have them."
  TOPIC-PET:
    description: Talking about pets.
    concepts: [PET, null]
    match: [{key: PET}, {object: PET, shape: [event, possess, bare, phrase, commit]}, {subject: PET}, {shape: [state, event], subject: PET}]
    weight: 2
    examples: ["my cat is sleeping", "my dog is lovely", "my dog is old", "I fed the cat",
               "my bird sings", "I have a kitten", "the dog is barking", "my pet rabbit"]
    reply: "Animals are such good company."
  TOPIC-HOBBY:
    description: Talking about hobbies.
    concepts: [HOBBY, "*"]
    match: [{key: HOBBY}, {object: HOBBY, shape: [event, possess, bare, phrase, commit]}, {subject: HOBBY}]
    weight: 2
    examples: ["I was gardening", "I knitted a scarf", "I read a book", "I did a crossword",
               "I painted a picture", "I'm doing a puzzle", "I planted flowers",
               "I played cards"]
    reply: "What a nice way to spend time."
