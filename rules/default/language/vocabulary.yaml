kind: vocabulary
version: 1
language: en
grammar: en.lark
description: >
  English words for the sentence shapes of grammars/en.lark. Each category (a terminal of the
  grammar) maps concepts to the words that denote them; `-` collects words with no concept.
  Multi-word entries ("thank you", "of course not") win over their parts. A word listed
  under two senses needs a `choose` rule, or the first sense is used (and `check` warns).
max_tokens: 48
fillers: [um, umm, uh, uhh, er, erm, hmm, hm, mm, ah, oh, so, just, really, quite, too,
  lot, uhm, ehm, a, an, the, some, any, these, those, of, to, for, at, in, on, with, about, from,
  and, or, then, again, also, actually, honestly, please, anyway, sort, robot, dear, sweetie,
  all, much, more, extremely, darling, sweetheart, honey, hun, hon,
  dearie, duck, lovey, ducky, only, dark, white, plain, totally, awfully, terribly, outside,
  up, out, over, by, as,
  ooh, oooh, aw, aww, awww, phew, whew, mmm, mmmm, ahh, ahhh, ooo,   # interjections
  if, because, since, even, ever, yet, inside, around, back, away, one, two, three, four, five,
  six, seven, eight, nine, ten, after, during, until, till, every]
markers:
  # meaning beside the grammar: kept out of the parse, attached to the clause they stand in
  SENTENCE-END: [".", "!", ";", ",", especially, specially]   # "I do, especially dark ones"
  QUESTION-MARK: ["?"]   # a boundary that stays with the clause it ends (relevance: asking)
  CONTRAST: [but, however, whereas, "except that", "and now", "and yet", "but now"]
  CONCESSION: [though, although, "even though", "mind you", "then again", "even so",
               "that said", "having said that", "all the same"]
  # "this morning" is about now unless the verb is past ("I'm chilly this morning" / "I was
  # cold this morning"): the verbs was, were, been, had carry PAST
  THIS-MORNING: ["this morning", "this afternoon"]
  PAST: [yesterday, "last night", "last week", "last month", "last year",
         earlier, ago, "an hour ago", "used to", "in the past", previously, before,
         "when i was younger", "the other day", once, formerly]
  PRESENT: [now, "right now", "at the moment", today, tonight, currently, "these days",
            # a comparison with the past is about now ("colder than yesterday")
            "than yesterday", "than before", "than earlier", "than last night",
            "than this morning", "than usual", "than ever",
            anymore, "any more", "at present", "just now", "for now", presently]
  SOMEWHAT: ["a little", "a bit", "a little bit", "a wee bit", "wee bit", bit, little,
             slightly, somewhat, "kind of", "sort of", kinda, sorta, "a tad", tad,
             "a touch", "a smidge", "a little yes", partly]
  SOMETIMES: [sometimes, "now and then", "now and again", occasionally, "from time to time",
              "at times", "quite often", often, "every now and then",
              # how often is how much: "on and off", "usually", "most days" alone are a yes
              "on and off", "off and on", "every so often", "every now and again", usually,
              mostly, "most days", "some days", "most of the time", "a lot of the time",
              "much of the time", "all the time", "more often than not",
              frequently, "most evenings", "most nights", "some nights", "some evenings",
              "every day", "every night", "every evening", "once in a while", "comes and goes",
              "it comes and goes", "on and off all day"]
  YES-DEGREE: [absolutely, definitely, certainly, totally, completely, "very much",
               "very much so", "for sure",
               # how much: "loads", "a lot", "too much" alone are a yes
               "a lot", lots, loads, "quite a lot", "an awful lot", "a great deal", hugely,
               tons, heaps, "loads and loads", "too much", "far too much", enormously,
               massively, "big time", "like mad", "no end",
               very]   # "very!" alone; inside a clause an intensifier ("not very" is "not")
  # when something happens ("usually in the evenings"): no time of its own, past or present
  USUAL-TIME: ["in the evenings", "in the evening", "at night", "at nights", "in the mornings",
                "in the afternoons", "at weekends", "on weekends", "at the weekends", evenings,
                nights, mornings, afternoons, weekends, "of an evening", "of a night"]
  HEDGE: [probably, "i reckon", "i would say", apparently, presumably, "i believe",
          "more or less", rather, always, lately, recently, still, already]
relevance:
  # which clause answers a question (docs/language.md); a researcher edits this, not Python
  others: [OTHER-PERSON, FAMILY, FRIEND, PET]   # subjects that are someone else
  past: [PAST]
  present: [PRESENT]
  boundaries: [BOUNDARY]
  contrast: [CONTRAST]
  concession: [CONCESSION, SHOULD]   # "yes, though not much", "yes, but I shouldn't eat
                               # too many": a concession or a duty qualifies the yes/no before it
  later: [PUT-OFF]             # a promise followed by "later" is about later ("I'll eat later",
  promises: [commit]           # "I'll go to bed at ten"), not now
  abilities: [ABLE]            # "can you sing?", "can you play the piano?": a request asked with
  skills: [SKILL]              # "can" and ending in a skill asks what the robot can do
  foreign: [FOREIGN]           # "me gusta el chocolate": at least half another language
  foreign_share: 0.5           # ... when its words are at least this share of the known ones
  visits: [COME, CALL]         # someone else's visit or call is about the person: "my
                               # children never visit" answers "do you feel lonely?"
  hedges: [HEDGE]
  incomplete: [short, taste]   # "I am ...", "I love ..." with words nobody knows after: no answer
  thing_shapes: [state]        # a question's `things` ("they") answer as a state only: things
                               # are delicious; only people like, want or do ("they love them")
  free: [ACTION]               # committing to any action answers a request
  clarify: 0.5                 # ask once below this confidence; false reproduces the paper
  echo: 1                      # a topic clause this short beside an explicit yes/no says the
                               # question back ("Cold? No."): the yes/no decides; 0 never
  asking:                      # questions back to the robot ("are you cold?", "why?") do not
    shapes: [ask, query, wh]   # answer, unless they presuppose the answer through `relations`
    concepts: [QUESTION]       # or `acts` ("could you turn the heating up?"): these shapes,
    marks: [QUESTION-MARK]     # intentions whose first concept is-a QUESTION, and a clause of
    words: 1                   # at most `words` words ending in a mark ("Cold?", "later, ok?")
    answers: [RHETORICAL-YES, LATER]   # ... unless it is an answer asked ("why not?", "who
                                       # doesn't?", "later?", "can it wait?")
    requests: [REQUEST]        # an intention that is-a REQUEST asks for something: it answers
                               # as a statement would ("can you play some jazz?")
    presupposing: [NEED]       # a question back answers through these ("could you turn the
                               # heating up?"), not through a comfort state ("is the heating on?")
  scoring:                     # points a match rule earns for what it names (less is-a distance);
    key: 100                   # the best-scoring rule's intention is the clause's
    subject: 105
    object: 60
    shape: 50
    negation: 5
  others_answer: false
  past_answers: false
  acts:
    REQUEST: {affirmative: [ACCEPTANCE, NO-TROUBLE, FINE-BY-ME, HERE-YOU-ARE], negative: [EXCUSE, BUSY-WITH, EAT, ATE]}
  relations:                   # focus (or a concept on the question's path) -> yes / no
    COLD: {affirmative: [NEED-WARMTH, HEATER], negative: [NEED-COOLING, COOLER, COMFORT]}
    HOT: {affirmative: [NEED-COOLING, COOLER], negative: [NEED-WARMTH, HEATER, COMFORT]}
    HUNGRY: {affirmative: [EAT], negative: [ATE, COMFORT]}
    # tired and sleepy answer each other ("I'm not tired" to "are you sleepy?")
    TIRED: {affirmative: [NEED-REST, SLEEPY], negative: [ENERGY, AWAKE, COMFORT]}
    SLEEPY: {affirmative: [NEED-REST, BED, TIRED], negative: [ENERGY, AWAKE, COMFORT]}
    LONELY: {affirmative: [MISS, NEED-COMPANY, NOBODY],
             negative: [COMPANY, COMFORT, HAPPY, EXCUSE, BUSY-WITH, COME, CALL]}   # "I keep
                               # busy", "my daughter visits every day", "my son rings me"
    PAIN: {affirmative: [ILL], negative: [COMFORT]}
    # what gives a person a headache or makes them ill is not liked ("music gives me a
    # headache", "chocolate makes me sick", "they're horrible")
    LIKE: {affirmative: [LIKE], negative: [DISLIKE, HEADACHE, ILL]}
    # a request's own action: doing it is a yes, "I'm not holding your hand" a no
    TOUCH: {affirmative: [TOUCH]}
    HOLD: {affirmative: [TOUCH]}
    PAT: {affirmative: [TOUCH]}
    SHAKE-HANDS: {affirmative: [TOUCH, GREETING]}   # "howdy!" to "shall we shake hands?"
  questions:
    QUESTION/TEMPERATURE/COLD: {}   # the paper's question: the defaults
    QUESTION/LIKE/CHOCOLATE:
      things: [THEY]            # "they're lovely": "they" can be the chocolates asked about
      # eating it is liking it ("I could eat it all day"), never eating it is not ("I never eat it")
      relations: {CHOCOLATE: {affirmative: [TASTY, EAT], negative: [NASTY]}}
    QUESTION/LIKE/MUSIC:
      # "shall we listen to some music?" is also an invitation: an excuse declines it
      relations: {MUSIC: {affirmative: [PLAY, LISTEN, SING, SONG], negative: [EXCUSE]}}
    QUESTION/PAIN:
      relations: {PAIN: {affirmative: [ILL], negative: [COMFORT, NOTHING]}}
rewrites:
  "won't": "will not"
  "wont": "will not"
  "can't": "can not"
  "cant": "can not"
  "cannot": "can not"
  "shan't": "shall not"
  "ain't": "am not"
  "dont": "do not"
  "doesnt": "does not"
  "didnt": "did not"
  "isnt": "is not"
  "arent": "are not"
  "wasnt": "was not"
  "couldnt": "could not"
  "wouldnt": "would not"
  "shouldnt": "should not"
  "havent": "have not"
  "hasnt": "has not"
  "im": "i am"
  "night's": "nights"      # "a good night's sleep" (not "night is")
  "its": "it is"          # speech recognition drops the apostrophe; the possessive is rare
  "ive": "i have"
  "youre": "you are"
  "thats": "that is"
  "whats": "what is"
  "hows": "how is"
  "let's": "let us"
  "lets": "let us"
  "gonna": "going to"
  "wanna": "want to"
  "gotta": "have to"
  "okey": "okay"
  "let me": "i will"
  "i would like that": "i would love that"
  "i would like to": "i will"
  "i would like": "i want"
  "could i have one": "yes please"
  "can i have one": "yes please"
  "may i have one": "yes please"
  "could i have": "i want"
  "can you get me": "i want"
  "could you get me": "i want"
  "would you get me": "i want"
  "will you get me": "i want"
  "get me": "i want"
  "can i have": "i want"
  "may i have": "i want"
  "could i get": "i want"
  "can i get": "i want"
  "would you like": "do you like"
  "i would love that": "that would be lovely"   # an acceptance, not "i want that"
  "i would love it": "that would be lovely"
  "i would love to": "i will"
  "i would love": "i want"
  # negation raised over a thought or a saying: "I don't think I'm cold" is "I'm not cold"
  "i do not think i am": "i am not"
  "i do not think it is": "it is not"
  "i do not think i have": "i do not have"
  "i do not think i": "i do not"
  "i do not think it": "it does not"
  "i do not think that i am": "i am not"
  "i do not think that it is": "it is not"
  "i do not think that i have": "i do not have"
  "i do not think that i": "i do not"
  "i do not think that it": "it does not"
  "i do not think that is": "that is not"   # "I don't think that's a good idea"
  "i do not think this is": "this is not"
  "i do not believe i am": "i am not"
  "i do not believe it is": "it is not"
  "i do not believe i have": "i do not have"
  "i do not believe i": "i do not"
  "i do not believe it": "it does not"
  "i do not believe that i am": "i am not"
  "i do not believe that it is": "it is not"
  "i do not believe that i have": "i do not have"
  "i do not believe that i": "i do not"
  "i do not believe that it": "it does not"
  "i would not say i am": "i am not"
  "i would not say it is": "it is not"
  "i would not say i have": "i do not have"
  "i would not say i": "i do not"
  "i would not say it": "it does not"
  "i would not say that i am": "i am not"
  "i would not say that it is": "it is not"
  "i would not say that i have": "i do not have"
  "i would not say that i": "i do not"
  "i would not say that it": "it does not"
  "i would not have said i am": "i am not"
  "i would not have said it is": "it is not"
  "i would not have said i have": "i do not have"
  "i would not have said i": "i do not"
  "i would not have said it": "it does not"
  "i would not have said that i am": "i am not"
  "i would not have said that it is": "it is not"
  "i would not have said that i have": "i do not have"
  "i would not have said that i": "i do not"
  "i would not have said that it": "it does not"
  "can not say i am": "i am not"           # litotes: "I can't say I am" is "I'm not"
  "can not say that i am": "i am not"
  "can not say i do": "i do not"
  "can not say that i do": "i do not"
  "can not say i have": "i do not have"
  "can not say i feel": "i do not feel"
  "can not say i like": "i do not like"
  "can not say i want": "i do not want"
  "can not say it is": "it is not"
  "can not say that it is": "it is not"
  "can not say it does": "it does not"
  # wishing a room were warmer is finding it cold ("it could be warmer")
  "could be warmer": "is a bit cold"
  "could be a bit warmer": "is a bit cold"
  "could be a little warmer": "is a bit cold"
  "could be cooler": "is a bit hot"
  "could be a bit cooler": "is a bit hot"
  "could be a little cooler": "is a bit hot"
  "am all set": "am fine"                 # American "I'm all set": no thanks
  "i doubt i am": "i am not"
  "i doubt it is": "it is not"
  "i doubt that i am": "i am not"
  "i doubt that it is": "it is not"
  "i doubt i": "i do not"
  "i would rather not": "i do not want to"
  "i would rather": "i prefer"
  "i would prefer not": "i do not want to"
  "i would rather you did not": "i do not want to"
  "i would prefer": "i prefer"
  "could do with": "want"
  "would not mind": "want"
  "fancy": "want"
  "what is for": "what about"
  "if you do not mind": ""
  "do not really": "do not"
  "not all that": "not"
  "not that": "not"
  "does not really": "does not"
  "did not really": "did not"
  "am not really": "am not"
  "am not keen on": "do not like"
  "not keen on": "do not like"
  "am not a big fan of": "do not like"
  "am not a big fan": "do not like it"
  "am not a fan of": "do not like"
  "am not a fan": "do not like it"
  "am a big fan of": "like"
  "am a big fan": "like it"
  "do not care for": "do not like"
  "care for": "like"
  "never cared for": "did not like"
  "never really cared for": "did not like"
  "did not care for": "did not like"
  "cared for": "liked"
  "nothing hurts": "it does not hurt"
  # a pain that has gone, stopped or eased is no pain
  # a state that has gone is over ("my head hurt this morning but it's gone")
  "it is gone": "it is better now"
  "it has gone": "it is better now"
  "it is gone now": "it is better now"
  "it has gone now": "it is better now"
  "it went away": "it is better now"
  "it has passed": "it is better now"
  "pain is gone": "no pain"
  "pain has gone": "no pain"
  "pain went away": "no pain"
  "pain has gone away": "no pain"
  "pain has passed": "no pain"
  "pain has eased": "no pain"
  "pain eased off": "no pain"
  "pain has eased off": "no pain"
  "pain has cleared up": "no pain"
  "ache is gone": "no ache"
  "ache has gone": "no ache"
  "ache went away": "no ache"
  "ache has gone away": "no ache"
  "ache has passed": "no ache"
  "ache has eased": "no ache"
  "ache eased off": "no ache"
  "ache has eased off": "no ache"
  "ache has cleared up": "no ache"
  "headache is gone": "no headache"
  "headache has gone": "no headache"
  "headache went away": "no headache"
  "headache has gone away": "no headache"
  "headache has passed": "no headache"
  "headache has eased": "no headache"
  "headache eased off": "no headache"
  "headache has eased off": "no headache"
  "headache has cleared up": "no headache"
  "stopped hurting": "does not hurt"
  "stopped aching": "does not hurt"
  "has stopped hurting": "does not hurt"
  "is stopped hurting": "does not hurt"
  "does not hurt any more": "does not hurt"
  "does not hurt anymore": "does not hurt"
  "nothing is hurting": "it does not hurt"
  "i do not feel like it": "i do not want to"
  "do not feel like it": "do not want to"
  "i am partial to": "i like"
  "am very partial to": "like"
  "i will pass": "never mind"
  "what is up": "how are you"
  "what are you up to": "what are you doing"
  "do not let me forget": "remind me"
  "let us": ""
  # liking or not minding a state is being at ease in it ("I like being on my own")
  "like being": "am happy"
  "love being": "am happy"
  "enjoy being": "am happy"
  "do not mind being": "am happy"
  # the present perfect goes on now ("it's been cold all day"); "I've been better" is a complaint
  "have been better": "am not great"
  "has been better": "is not great"
  "is been better": "is not great"
  "have been": "am now"
  "has been": "is now"
  "is been": "is now"
  # too much of a quality is not liked ("too sweet for me")
  "too sweet": "not for me"
  "too rich": "not for me"
  "too sugary": "not for me"
  "too sickly": "not for me"
  "too noisy": "not for me"
  "am feeling": "feel"
  "am not feeling": "do not feel"
  "never feel": "do not feel"   # "I never feel the cold": not now either
  "rarely feel": "do not feel"
  "seldom feel": "do not feel"
  "hardly feel": "do not feel"
  "hardly ever feel": "do not feel"
  "rarely get": "do not get"
  "seldom get": "do not get"
  "hardly ever get": "do not get"
  "never get": "do not get"
  "is feeling": "feels"
  "is not feeling": "does not feel"
  "are feeling": "feel"
  "are not feeling": "do not feel"
  "was feeling": "felt"
  "been feeling": "felt"
  "am fond of": "like"
  "am not fond of": "do not like"
  "am not very fond of": "do not like"
  "is not fond of": "does not like"
  "are not fond of": "do not like"
  "not overly fond of": "do not like"
  "am not crazy about": "do not like"
  "am not mad about": "do not like"
  "am not a lover of": "do not like"
  "could murder": "want"      # "I could murder a cup of tea"
  "is fond of": "likes"
  "am a fan of": "like"
  "am keen on": "like"
  "am sick of": "hate"
  "am tired of": "hate"
  "am fed up with": "hate"
  "o k": "okay"
  "no the": "no ,"            # speech recognition drops the comma: "no the heating's on"
  "not really the": "not really ,"   # "not really the neighbours are very good"
  "not at all the": "not at all ,"
  # a demonstrative names the same window or door ("close that window")
  "close that": "close the"
  "shut that": "shut the"
  "open that": "open the"
  "a good old": "a"           # "a good old sing-song": an intensifier
  "is it going to": "will it"
  "are you going to": "will you"
  "am i going to": "will i"
  "am not going to": "will not"
  "is not going to": "will not"
  "are not going to": "will not"
  "am going to": "will"
  "is going to": "will"
  "are going to": "will"
  "so much": ""
  "not since": "not any more"   # "not since Tuesday": not now
  "to be honest": ""
  # a clause joined by "and" / "so" is a clause of its own: a time word before it stays with
  # the clause it ends ("I was up at four this morning so I could do with a lie down")
  "and i": ", i"
  "and it": ", it"
  "and my": ", my"
  "me and my": "me my"       # ... but "me and my husband are cold" keeps its subject
  "so i": ", i"
  "so yes": ", yes"          # the reason, then the answer ("I had a nap earlier so no")
  "so yeah": ", yeah"
  "so no": ", no"
  "and yes": ", yes"         # "... the house feels very empty and yes I do get lonely"
  "and no": ", no"
  "yes and no": "it depends"   # ... but "yes and no" stays unsure
  # a filler inside a fixed phrase ("my hands are all sticky") does not break it
  "are all": "are"
  "is all": "is"
  "am all": "am"
  "am all right": "am alright"   # ... but "all right" stays one phrase
  "is all right": "is alright"
  "are all right": "are alright"
  # what has been on is on ("the heating's been on all morning")
  "is been on": "is on"
  "has been on": "is on"
  "came on": "is on"         # "the heating came on"
  "has come on": "is on"
  "i had some": "i ate some"   # having had some food is having eaten ("I had some soup")
  "i have had some": "i ate some"
  "we had some": "we ate some"
  "and i had some": ", i ate some"
  "so i had some": ", i ate some"
  "my late": "my"            # "my late husband": the husband, not a time
  "give us": "give me"       # British "give us your hand"
  "do not much care for": "do not like"
  "do not much like": "do not like"
  "have gone off it": "do not like it"
  "have gone off them": "do not like them"
  "have gone off chocolate": "do not like chocolate"
  "went off it": "do not like it"
  "have got a sweet tooth": "love sweet things"
  "have a sweet tooth": "love sweet things"
  "got a sweet tooth": "love sweet things"
  "chocoholic": "fan of chocolate"
  # a degree inside a fixed phrase ("my hands are a bit sticky") does not break it
  "hands are a bit": "hands are"
  "hands are a little": "hands are"
  "hands are a little bit": "hands are"
  # a duty under a condition is not a promise: "I'd have to get up" is an excuse, not a yes
  "would have to": "should"
  "would need to": "should"
  # a room that has cooled is cooler ("it was hot earlier but it's cooled down")
  "cooled down": "cooler"
  "cooled off": "cooler"
  "cooled right down": "cooler"
  # unsure how much is a little: "maybe a little" is a (weak) yes
  "maybe a little": "a little"
  "maybe a bit": "a bit"
  "maybe a little bit": "a little bit"
  "maybe slightly": "slightly"
  "perhaps a little": "a little"
  "perhaps a bit": "a bit"
  "perhaps a little bit": "a little bit"
  "possibly a little": "a little"
  "possibly a bit": "a bit"
  "maybe a touch": "a touch"
  "perhaps a touch": "a touch"
  "maybe a tad": "a tad"
  "maybe a wee bit": "a wee bit"
  "i suppose a bit": "a bit"
  "i suppose a little": "a little"
  "i guess a bit": "a bit"
  "i guess a little": "a little"
  "i would say a bit": "a bit"
  "i would say a little": "a little"
  "am partial": "like it"            # "I'm partial (to it)"
  "partial to it": "like it"
  # things that are lovely are liked: "they" are the chocolates asked about (things:)
  "they are lovely": "they are delicious"
  "they are nice": "they are delicious"
  "they are gorgeous": "they are delicious"
  "they are great": "they are delicious"
  "they are good": "they are delicious"
  "they are beautiful": "they are delicious"
  "they are wonderful": "they are delicious"
  "they are divine": "they are delicious"
  "they are heavenly": "they are delicious"
  "they are my favourite": "they are delicious"
  "they are my favorite": "they are delicious"
  "you know": ""
  "i mean": ""
suffixes:
  "n't": [not]
  "'m": [am]
  "'re": [are]
  "'ll": [will]
  "'ve": [have]
  "'d": [would]
  "'s": [is]
choose:
  "no":
    - {next: [NOUN, ADJ], category: NOT}
    - {category: ANSWER}
  do:
    - {prev: [MODAL, WANT, NOT, YOU], category: VERB}
    - {next: [IT, END], category: VERB}
    - {category: DO}
  what:
    - {next: [END], category: SOCIAL}
    - {category: WH}
  does:
    - {prev: [START], next: [IT], category: DO}   # "does it hurt?" asks
    - {prev: [MODAL, WANT, NOT, YOU], category: VERB}
    - {next: [IT, END], category: VERB}
    - {category: DO}
  did:
    - {prev: [START], next: [IT], category: DO}   # "did it hurt?" asks
    - {prev: [MODAL, WANT, NOT, YOU], category: VERB}
    - {next: [IT, END, NOUN], category: VERB}
    - {category: DO}
  phone:
    - {prev: [START, MODAL, YOU, I, WE, NOT, WANT, DO], category: VERB}
    - {category: NOUN}
  pet:
    - {prev: [POSS], category: NOUN}
    - {category: VERB}
  well:
    - {prev: [START], category: ""}
    - {category: ADJ}
  alright:
    - {prev: [BE, FEEL], category: ADJ}
    - {category: ANSWER}
  okay:
    - {prev: [BE, FEEL], category: ADJ}
    - {category: ANSWER}
  ok:
    - {prev: [BE, FEEL], category: ADJ}
    - {category: ANSWER}
  like:
    - {prev: [START, ADJ, BE], category: ""}
    - {category: PREF}
  not:
    # "not" alone is an answer ("not really", "not very" with the fillers gone); before a
    # word it negates it, so "not really cold" and "not very hungry" are "not cold/hungry"
    - {prev: [START, ANSWER, SOCIAL, ADJ, NOUN, VERB],
       next: [END, I, WE, IT, YOU, POSS, ANSWER, SOCIAL, PREF], category: ANSWER}
    - {category: NOT}
  know:
    # speech recognition hears "no" as "know": first, before a thanks, a person or the end
    - {prev: [START], next: [END, SOCIAL, I, IT, WE, ANSWER, NOT], category: ANSWER}
    - {category: VERB}
  fine:
    # "fine" alone agrees to a request ("fine!") and is a comfort state to a question
    - {prev: [START], next: [END], category: ANSWER}
    - {category: ADJ}
  cool:
    # "cool" before a thanks is "fine" ("I'm cool, thanks"); elsewhere, alone too, cool air
    - {next: [SOCIAL], category: ANSWER}
    - {category: ADJ}
  exactly:
    # "exactly!" agrees; inside a clause it is an intensifier ("what are you exactly?")
    - {prev: [START], next: [END], category: ANSWER}
    - {category: ""}
  here:
    # "here" alone offers ("here!" to "will you hold my hand?"); elsewhere it is a filler
    - {prev: [START], next: [END], category: ANSWER}
    - {category: ""}
  there:
    # ... and so does "there" alone; elsewhere it is a pronoun ("there is a draught")
    - {prev: [START], next: [END], category: ANSWER}
    - {category: IT}
  baking:
    # "I'm baking (in here)": hot, and busy baking (BAKING); "I'm baking a cake": cooking
    - {prev: [BE], next: [END, IT], category: ADJ}
    - {category: VERB}
  hardly:
    - {next: [END], category: ANSWER}   # "hardly!"; "I'm hardly cold" negates
    - {category: NOT}
  rarely:
    - {next: [END], category: ANSWER}   # "rarely!"; "I rarely feel the cold" negates
    - {category: NOT}
  seldom:
    - {next: [END], category: ANSWER}
    - {category: NOT}
  never:
    - {next: [END], category: ANSWER}   # "never!", "Tired? Me? Never."
    - {category: NOT}
  love:
    # "love" after an answer, a thanks or a state and before no object is a term of
    # endearment ("no love", "thanks love", "I'm fine, love"), not the verb ("love it")
    - {next: [IT, POSS, NOUN, VERB, YOU, PREF], category: PREF}
    - {prev: [START, ANSWER, NOT, SOCIAL, ADJ, PHRASE, IT, NOUN], category: ""}
    - {category: PREF}
words:
  I:
    -: [i, me, myself, mine]
  WE:
    -: [we, us, ourselves]
  IT:
    -: [it, this, that, everything, something, everyone, him, them, there, things, ones,
        weather's, em, "'em"]
    OTHER-PERSON: [he, she, somebody, someone]
    THEY: [they]
    NOBODY: [nobody, "no one", noone, no-one, "not a soul", "nobody at all"]
  YOU:
    ROBOT: [you, yourself, ya, u, robots]   # "do robots eat chocolate?" asks the robot
  POSS:
    -: [my, your, our]
    OTHER-PERSON: [his, her, their]
  BE:
    -: [am, is, are, be, being, seem, seems, look, looks, sound, sounds,
        going, get, getting, gets, got, become, stay]
    PAST: [was, were, been, became]
  FEEL:
    FEEL: [feel, feels, felt, feeling]
  HAVE:
    -: [have, has, having]
    PAST: [had]
  WANT:
    WANT: [want, wants, wanted, need, needs, needed, wish, hope]
  MODAL:
    SHOULD: [should, ought]   # "yes, but I shouldn't": a duty, not a promise or a refusal
    WILL: [will, would, shall, must, might, may, "going to", "have to", "has to",
           "had to", "need to", "try to"]
    CAN: [could]
    ABLE: [can]     # "can you sing?" asks what the robot can do (relevance: abilities)
  DO:
    -: [do, does, did]
  NOT:
    -: [not, never, "no", hardly, rarely, seldom]
  PREF:
    PREFER: [prefer, prefers, preferred]
    LIKE: [like, likes, liked, love, loves, loved, enjoy, enjoys, enjoyed, adore,
           "fond of", "crazy about", "a fan of", "keen on", adores, "can not get enough of",
           "mad about", "nuts about", "a sucker for"]
    DISLIKE: [hate, hates, hated, dislike, dislikes, detest, "can not stand", "sick of",
              "fed up with", "tired of", detests, "can not bear", "can not abide",
              "drives me mad", "drives me crazy", "drives me up the wall", "does my head in",
              "gets on my nerves", "get on my nerves"]
  WH:
    WHAT: [what, which]
    HOW: [how]
    WHY: [why]
    WHERE: [where]
    WHEN: [when]
    WHO: [who, whom]
  ANSWER:
    AFFIRMATIVE: ["yes", yeah, yep, yup, yea, sure, okay, ok, alright, "all right", "of course",
                  "i think so", "sounds good", "go ahead", "you bet", "that would be nice", indeed, aye,
                  "i would love that", "with pleasure", "that is fine", uhuh, "mm hmm",
                  mm-hm, mm-hmm, mhm, uh-huh, "uh huh", "i am afraid so", "i would not say no",
                  "sure thing", "tell me about it", "and how", "is it ever", "not half",
                  "you can say that again", "you are not wrong", "too right", "sure is", "sure am", "sure do", yes-yes,
                  "would be lovely", "would be nice", "would be great", "that would be lovely",
                  "sounds lovely", "that sounds nice",
                  "i should say so", "i should think so", "i would say so", "you could say that",
                  "i will say",
                  "i suppose so", "i guess so", "reckon so", "i reckon so", "you betcha", betcha, "if you like", "if you want", "if you must",
                  "if i must", yum, yummy, "yum yum",
                  yeh, yess, yesss, yeahh, yah, mhmm, mmhmm, "mm hm", "mmm hmm"]
    # answers that stay answers when said as a question ("why not?", "who doesn't?")
    RHETORICAL-YES: ["why not", "who does not", "who would not", "yes please", "why ever not",
                     "who can resist", "can you blame me",
                     # "when am I not?": always, a dry yes
                     "when am i not", "when is it not", "when do i not", "when have i not",
                     "when are they not", "when does it not", "is the pope catholic",
                     "is the pope a catholic", "does a bear", "do bears"]
    ACCEPTANCE: ["go on then", "go on", "happy to", "i am happy to", "i do not mind",
                 "do not mind", "i would be glad to", "glad to", "i would be happy to",
                 "no problem", "come here", "there there", "okie dokie", "okey dokey",
                 "fine by me", "put it there", "alright then", "okay then", "course",
                 "poor thing", "you poor thing", "here you are then", "give it here",
                 "pleased to meet you", "nice to meet you", "i do not mind at all",
                 "let us do it", "why not let us",
                 "poor you", "you poor love", "poor love", "poor dear", "you poor dear",
                 "give me your hand", "give me your arm", "give me your feet",
                 "give me your paw", "give them here", "be friends", "let us be friends",
                 "no bother", "no bother at all", "not a problem", "no trouble",
                 "no trouble at all", "be my guest", "by all means", "i would be delighted",
                 gladly, "delighted to", "come on then", "since you asked nicely",
                 "since you asked", "seeing as you asked", "as you asked so nicely",
                 # a condition that grants the request ("if you're quick", "if it helps")
                 "if you are quick", "if you are quick about it", "if it is quick",
                 "as long as you are quick", "as long as it is quick", "only if you are quick",
                 "if it helps", "if it helps you", "if it will help", "if it makes you happy",
                 "if it makes you feel better", "if you insist", "if you really want",
                 "if you really want to", "if you want me to", "if you would like",
                 "if you wish", "if i have to", "just this once", "just the once",
                 "if it is only quick", "if you are gentle", "as long as you are gentle",
                 "only for a minute", "just for a minute", "for a minute", "only for a moment",
                 "just for a moment", "but only for a minute", "but just for a minute",
                 "just quickly", "but quickly", "quickly then"]
    NEGATIVE: ["no", nope, nah, "of course not", "not at all", "no thanks",
               "no thank you", "i do not think so", "absolutely not", "definitely not",
               "certainly not", "not today", "not exactly", "i would rather not",
               "not for me", "no sir", uh-uh, nuh-uh, "uh uh", mm-mm, "not much",
               "not that much", "not especially", "not particularly", "not anymore",
               "not any more", "no longer", "i am afraid not", "no can do",
               "not my thing", "not my cup of tea", "not keen", "i am not keen",
               "not so much", "not just now", "not at the moment", "not right now",
               "not this time", never, not, "not fussed", "not bothered", "not that bothered",
               "not that fussed", "not too bothered", "not too fussed",
               "not a fan", "not a big fan", "not much of a fan", "not really a fan",
               "i would not say so", "i would not say that", "i doubt it", "far from it",
               "not in the slightest", "nothing for me", "not for me thanks",
               "never touch it", "never touch the stuff",
               "not likely", hardly, rarely, seldom, "not a lot", "not lots", "not loads", "i should think not", "i should hope not",
               noo, nooo, noooo, naw, nay, nae, "nuh uh", "no no no", know]
    UNCERTAIN: [maybe, perhaps, possibly, "it depends", "hard to say", "who knows",
                "not sure", "i guess", "i suppose", "i wonder", "could be", "i do not know",
                "dunno", "no idea", "no clue", "yes and no", "can not say", "hard to tell",
                "can not tell", "not sure really", "take it or leave it",
                "i can take it or leave it", "can take it or leave it"]
    # putting it off to another time: a clause it follows is about then ("I'll eat later")
    PUT-OFF: [later, "later on", "maybe later", "another time", "some other time", "another day",
              "maybe tomorrow", "in a bit", "in a little bit", "in a while", "in a little while",
              # a time on the clock ("I'll go to bed at ten")
              "at one", "at two", "at three", "at four", "at five", "at six", "at seven",
              "at eight", "at nine", "at ten", "at eleven", "at twelve", "at bedtime",
              "at teatime", "at lunchtime", "at dinnertime", "later tonight", "later today"]
    LATER: ["not now", "wait a minute", "in a minute", "hold on",
            "give me a minute", "just a moment", "one moment", "not yet",
            "wait a moment", "in a moment",
            "in a sec", "in a second", "just a sec", "just a second", "one sec", "one second",
            "hang on", "hang on a sec", "hang on a minute", "hang on a second", "half a mo",
            "in a mo", "just a mo", "when i have finished",
            "once i have finished", "when i am done", "after my programme", "after this",
            "can it wait", "can that wait", "could it wait", "give me a sec",
            "give me a second", "give me a moment", "in a tick", "just a tick", wait,
            "have to wait", "will have to wait"]
    REFUSE: ["no way", "leave me alone", "i refuse", "forget it", "do not bother me",
             "do not be silly", "do not be daft", "that is silly", "how silly",
             "not a chance", "can not reach", "can not bend down", "ask someone else",
             "get someone else", "someone else can do it"]
    NOTHING: [nothing, "never mind", "no comment", "nevermind", "skip", "pass", whatever,
              "nothing to say", "no answer", "nothing really"]
    AGREE: [agree, exactly, "true", "that is true", "that is right", "you are right",
            "good idea", "fair enough", "i agree", "me too", "same here", precisely]
    DISAGREE: [disagree, "you are wrong", "that is wrong", "not true", "that is not true",
               "that is not right", "i disagree", nonsense, rubbish, "not a good idea",
               "bad idea", "a bad idea", "not a very good idea", "not such a good idea"]
    FINE-BY-ME: [fine, cool]   # "fine" alone (see choose: fine); "cool, thanks" (see choose: cool)
    HERE-YOU-ARE: [here, there]   # "here!", "there!" alone, holding something out (choose)
    OFFER: ["here you go", "here you are", "there you go", "here it is", "take my hand",
            "take my arm", "hold on to me",
            "here is my hand", "here is my arm", "there is my hand", "here is my hand then"]
  SOCIAL:
    # common words of other languages (none an English word): known, so spelling correction
    # does not turn them into English ("bitte" / "bitter"); an answer that is at least half
    # of them is not English (relevance: foreign), "ja ja, I'm freezing" is
    FOREIGN: [bitte, danke, nein, ich, bin, nicht, sehr, und, ist, mir, mich, habe, kalt,
              auch, das, der, schokolade, musik, müde, ja,
              el, los, las, muy, tengo, gusta, nada, gracias, bueno, frio, frío, calor,
              hambre, sueño, estoy, pero, mucho, poco, una, por, sí, también,
              je, suis, pas, très, tres, oui, merci, les, du, des, est, froid, chaud, faim,
              fatigué, beaucoup, bien, moi, aime, chocolat, musique,
              sono, freddo, caldo, stanco, grazie, molto, piace, io, anche, bene,
              ik, niet, heb, het, een, koud, muziek, hou,
              não, obrigado, obrigada, estou, muito,
              iie, desu, samui, atsui, arigatou, arigato, onaka, daijoubu, sumimasen,
              si, un, mi, le, de, que, es, il, fait, et, duele, dolor, cansado, cansada,
              encanta, j'adore, j'aime, c'est, j'ai, ça, va]
    GREETING: [hello, hi, hey, hiya, howdy, greetings, "good day", "hi there",
               "hello there", yo, "how do you do", "g'day", gday, "good day to you"]   # a formula, not a question
    MORNING: ["good morning", morning]
    AFTERNOON: ["good afternoon", afternoon]
    EVENING: ["good evening", evening]
    NIGHT: ["good night", goodnight, "night night", "sweet dreams",
            "sleep tight", nighty, "nighty night"]
    FAREWELL: [bye, goodbye, "good bye", "bye bye", "see you", "see you later", "take care",
               "see ya", farewell, cheerio, "talk to you later", "catch you later",
               "see you soon", "see you tomorrow"]
    THANKS: [thanks, "thank you", thx, cheers, "many thanks", "thanks a lot", "much obliged",
             grateful, appreciate, "thank you so much", "thank you very much", "ta",
             # politeness, not a degree ("kind of you to ask, but no"; "kind of" is SOMEWHAT)
             "kind of you", "that is kind of you", "how kind of you", "very kind of you",
             "that is very kind of you", "kind of you to ask", "nice of you to ask",
             "good of you to ask", "sweet of you to ask", "thank you for asking",
             "thanks for asking", "how kind", "that is kind", "that is very kind",
             "that is nice of you", "nice of you"]
    APOLOGY: [sorry, "excuse me", apologise, apologize, apologies, "my bad", "my fault",
              "forgive me", "pardon me", "i am sorry", oops]
    # "no worries": you're welcome, and a yes to a request (relevance: acts)
    NO-TROUBLE: ["no worries", "no worries at all"]
    WELCOME: ["you are welcome", "do not mention it", "my pleasure",
              "any time", anytime, "not at all thank you", "it is nothing"]
    AFFECTION: ["i love you", "i like you", "love you", "i missed you", "you are my friend",
                "you are my best friend", "i adore you", "you mean a lot to me", kiss,
                "i really like you", "i am fond of you", "i love you so much"]
    ARRIVE: ["i am home", "i am back", "i am here", "i have come back", "i came back",
             "i have arrived", "i got back", "i just got home", "honey i am home", "back home"]
    LEAVE: ["i am going out", "i am leaving", "i have to go", "i must go", "i am off",
            "i will be back", "i am going shopping", "i am heading out", "got to go",
            "i need to go", "i am going now", "i will go out"]
    REPEAT: [pardon, "come again", "say again", "say that again", "what did you say",
             "i did not hear", "i did not catch that", "repeat", "once more", "one more time",
             "i can not hear you", "speak up", "what was that", eh, huh, "sorry what", what]
  PHRASE:
    HOW: ["how are you", "how are you doing", "how is it going",
          "how are things", "how have you been", "how is everything", "how are you today"]
    PRAISE: ["good robot", "well done", "good job", "nice job", "clever robot", "good boy",
             "good girl", "you are the best", "you are amazing", "you are so cute",
             "aw cute", bravo, "how cute", "how sweet", "so cute", "you are so sweet",
             "you are so kind", "you are wonderful"]
    COMPLAINT: ["bad robot", "stupid robot", "go away", "what a pain", "you never listen",
                "you are no help", "you are getting on my nerves", "you are doing it wrong"]
  ADJ:
    COLD: [cold, chilly, cool, nippy, icy, shivering, frozen, parky, brr, brrr, brrrr,
           perishing, perished, goosebumps, numb, chilled, frosty, chattering, nithered,
           "teeth are chattering", "teeth chattering", "frozen stiff", "cold as ice",
           "brass monkeys", "can not feel my fingers", "can not feel my toes",
           "can not feel my feet", "can not feel my hands",
           "chilled to the bone", bitter, "like ice", "like blocks of ice", "like a block of ice",
           "like icicles", "bitterly cold", bitterly,
           colder, chillier, cooler, draughty, drafty, "a draught", "a draft", "a cold draught",
           "window is open", "door is open", "windows are open", "back door is open",
           "a cold draft"]
    FREEZING: [freezing]
    HOT: [hot, boiling, sweaty, sweating, sweltering, scorching, humid, muggy, roasting,
          stuffy, melting, stifling, "sweating buckets",
          "baking in here", "cooking in here", "baking hot", "like an oven", "like a sauna",
          scorcher, "a scorcher", sticky, "like a furnace", "like a greenhouse", overheating,
          overheated, tropical, "boiling hot", flushed, clammy, "hot and bothered",
          hotter]
    BAKING: [baking]   # see choose: baking
    WARM: [warm, toasty, "warm enough", "warm as toast", "nice and warm", warmer]
    TIRED: [tired, exhausted, weary, worn, "worn out", "run down", drained, knackered,
            fatigued, beat, shattered, pooped, fading, "dead on my feet", "tired out",
            tireder, wearier, bushed, "wiped out", wiped, zonked, "done in", "dog tired",
            "dead tired", "ready to drop", "on my last legs", flagging, "out of steam",
            "running on empty", frazzled, whacked, "cream crackered", "tuckered out", tuckered,
            "legs feel like lead", "legs are like lead", "like lead", "on my feet all day",
            "on my feet all morning", "run off my feet",
            puggled, "fair puggled", "fair done in",
            "washed out", jiggered, "dead beat", "bone tired"]
    ENERGY: [energetic, lively, awake, "wide awake", rested, "well rested", fresh, refreshed,
             # a rest taken is rest had ("I was tired after lunch but I had a nap")
             "had a nap", "had a rest", "had a lie down", "had a kip", "had a snooze",
             "had a sleep", "had a good sleep", "had a lovely sleep", "had a good rest",
             "had forty winks", "had a doze", "have had a nap", "have had a rest",
             "good nights sleep", "had a good night",
             "had a lie in", "had a lie-in", "had a long lie",
             "full of energy", "full of beans", "run a marathon", "could run a marathon", "fit as a fiddle", "raring to go",
             "full of life", "bright eyed", "bright and breezy", "fighting fit", "on top form",
             "on good form", perky, chipper]
    EXCUSE: ["feel silly", "feel daft", "feel stupid", "feel a fool",
             busy, "hands are full", "hands full", "hands are wet", "hands are dirty",
             "hands are covered", "hands are busy", "hands are mucky", "hands are greasy",
             "hands are messy", "hands are filthy", "covered in flour", "hands are floury",
             "hands are sticky", "in the middle of something", "in a hurry", rushing,
             "on my way out", "not in the mood", "too busy", occupied, "on the phone"]
    # a state too strong to do what is asked: the state, and an excuse to a request
    TOO-TIRED: ["too tired", "too worn out", "too exhausted", "too weak", "too knackered",
                "not up to it", "not up to that", "not feeling up to it"]
    TOO-SORE: ["too sore", "too stiff", "too achy", "back is too bad", "hands are too stiff",
               "back is playing up", "too painful"]
    TOO-ILL: ["too poorly", "too unwell", "too ill", "too sick", "too shaky", "hands are shaking",
              "hands are shaky", "hands shake", "hands are trembling"]
    HUNGRY: [hungry, starving, starved, peckish, famished, ravenous, starvin, "could eat a horse",
             rumbling,   # "my stomach's been rumbling for an hour"
             "tummy is rumbling", "stomach is rumbling", hungrier, "stomach is growling",
             "tummy is growling", "stomach is grumbling", "tummy is grumbling",
             "belly is rumbling", "stomach is empty", "tummy is empty", "belly is empty",
             "have not eaten", "had nothing to eat", "not eaten anything",
             "not had anything to eat", "nothing to eat all day", "not had anything",
             "have not had anything", "not had a thing", "have not had a thing",
             "have had nothing", "not eaten since", "have not eaten since", "not had my lunch",
             "not had my dinner", "not had my breakfast", "not had my tea", "skipped lunch",
             "skipped breakfast", "skipped dinner", "skipped my lunch", "skipped my breakfast",
             "missed lunch", "missed my lunch", "missed breakfast", "missed my breakfast"]
    FULL: [full, stuffed, "full up", satisfied, chockers, "chock full", "chock a block",
           "lost my appetite", "off my food", "gone off my food", "no appetite",
           "can not face food", "can not face eating", "could not eat a thing"]
    THIRSTY: [thirsty, parched, dry]
    SLEEPY: [sleepy, drowsy, "half asleep", yawning, "nodding off", "dozing off",
             "can barely keep my eyes open", "can hardly keep my eyes open", "eyes are heavy",
             sleepier,
             "can not keep my eyes open", "eyes are closing", "nod off", nodding,
             "dropping off", "drop off", dozy, "eyes keep closing", "keep nodding off",
             "keep dropping off", "eyes are getting heavy", "eyes getting heavy",
             "eyes feel heavy", "eyelids are heavy", "eyelids are getting heavy", "heavy eyes"]
    PAIN: [sore, painful, aching, achy, hurting, ouch, ow, "in agony", agony, agonising,
           agonizing, excruciating, "in pain",
           stiff, "playing up", "acting up", "giving me gyp", "giving me jip", "giving me gip", "giving me trouble",
           "bothering me", "killing me", tender, "giving me grief", niggling, twinging,
           stinging, smarting, "playing me up", "flaring up", "flared up", "playing up again"]
    ILL: [sick, ill, unwell, poorly, feverish, nauseous, queasy, "under the weather",
          "not well", terrible, awful, horrible, rough, crappy, lousy,
          "upset stomach", "upset tummy", "tummy is upset", "stomach is upset", "dodgy tummy"]
    FINE: [fine, well, "all good", better, "much better", "alright now", healthy, "okay now",
           grand, "right as rain", "pain free", alright, okay, ok,
           "never felt better", "never been better", "never better", "could not be better",
           "can not complain", "must not grumble", "could be worse", "never felt so good",
           "not too bad", "not so bad", "not half bad"]
    GOOD: [good, great, wonderful, fantastic, lovely, excellent, brilliant, super, perfect,
           nice, marvellous, splendid, pleasant, beautiful]
    TASTY: [delicious, tasty, scrumptious, scrummy, moreish, "to die for", lush, milky, creamy,
            crunchy, nutty, chewy, fruity, minty, gooey]
    NASTY: [disgusting, revolting, yuck, yucky, horrid, vile, gross, eww,
            "not nice", "horrible things"]
    BAD: [bad, "not good", "not great", worse, poor]
    DISLIKE: [allergic, intolerant]   # "I'm allergic": no to a liking question
    DIZZY: [dizzy, lightheaded, "light headed", giddy, faint, wobbly, spinning]
    HAPPY: [happy, glad, cheerful, joyful, delighted, pleased, merry, "in a good mood",
            chuffed, overjoyed, happier, cheerier, "more cheerful"]
    SAD: [sad, unhappy, down, depressed, miserable, gloomy, blue, heartbroken, upset, low,
          sadder,
          "in a bad mood", crying, tearful]
    LONELY: [lonely, alone, lonesome, isolated, "on my own", "by myself", lonelier, "on my tod",
             "house feels empty", "house is empty", "house feels very empty", "feels so empty",
             "house is so empty", "place feels empty", "house is very quiet", "house feels quiet",
             "on my lonesome", "all by myself", "by my lonesome", "nobody to talk to",
             "no one to talk to", "nobody to talk with", "no company", "do not have anyone",
             "have not got anyone", "have not got anybody", "do not have anybody"]
    COMPANY: ["plenty of company", "lots of friends", "good company"]
    BORED: [bored, boring, dull, "nothing to do", "fed up"]
    WORRIED: [worried, anxious, nervous, uneasy, concerned, stressed, tense, restless]
    SCARED: [scared, afraid, frightened, terrified, fearful, spooked, "scared of"]
    ANGRY: [angry, mad, annoyed, furious, irritated, cross, grumpy, frustrated, livid,
            irritable]
    CALM: ["heating is on", "fire is on", "got the fire on", "got the heating on",
           "radiator is on", "radiators are on", "heater is on", "heaters are on",
           "got the heater on", "fire is lit", "heating is up", calm, relaxed, peaceful, "at ease", comfortable, cosy,
           "wrapped up", "wrapped up warm", "well wrapped up", "bundled up", snug,
           "snug as a bug",
           cozy, content, serene, calmer, comfier, cosier, cozier, "more relaxed",
           "just right", "nice and cosy"]
    EXCITED: [excited, thrilled, "looking forward", eager, "can not wait"]
    SURPRISED: [surprised, amazed, shocked, astonished, wow, "oh my", "no way really",
                unbelievable, stunned]
    EMBARRASSED: [embarrassed, ashamed, shy, awkward, humiliated]
    GOOD-QUALITY: [cute, kind, sweet, clever, smart, funny, adorable, pretty, gentle, helpful,
                   friendly, handsome, soft, fluffy, "the best", amazing, charming]
    BAD-QUALITY: [annoying, stupid, useless, dumb, rude, loud, noisy, mean, irritating,
                  creepy, ugly, lazy, slow, silly, hopeless, "too loud"]
    RIGHT: [right, correct]
    WRONG: [wrong, incorrect, mistaken]
    FAVOURITE: [favourite, favorite]
    AGE: [old, young, age]
    QUIET: [quiet, silent, quieter]
  NOUN:
    COLD: ["cold feet", "cold hands"]
    HEADACHE: [headache, migraine, "head ache", "sore head", "splitting headache", pounding]
    # the heating or a fan by name: wanted, a yes; asked about ("is the heating on?"), nothing
    HEATER: [heating, heater, radiator, radiators, fire]
    COOLER: [fan, "air conditioning", aircon, ac, "air con"]
    NEED-WARMTH: [blanket, blankets, "turn the heater on", "put the heater on",
                  "switch the heater on", "turn on the heating", "put on the heating",
                  "switch on the heating", "turn on the heater", "turn the fire on",
                  "switch the fire on", "hot water bottle", "close the window",
                  "shut the window", "close the door", "shut the door", "heating up",
                  "turn the heating up", "turn the heating on", "put the heating on",
                  "switch the heating on", "turn up the heat", "turn the heat up",
                  "crank up the heat", "crank the heat up", "put the heat on", "turn the heat on",
                  "more heat", "light the fire", "put the fire on", "warm the room up",
                  "warm up the room"]
    NEED-COOLING: ["open the window", "open a window", "put the fan on", "turn the fan on",
                   "switch the fan on", "turn on the fan", "put on the fan", "put the air con on",
                   "turn the air con on", "turn on the air con", "put the air conditioning on",
                   "turn the air conditioning on", "turn the heater off", "turn the heater down",
                   "heating down", "turn the heating down", "heating off",
                   "turn the heat down", "turn the heat off", "some air", "fresh air",
                   "let some air in", "cool it down", "cool the room down"]
    NEED-REST: [kip, "a kip", "a snooze", "a doze", "shut eye", "some shut eye", "lie down",
                "forty winks", "go to bed", "sit down", "a nap",
                rest, "a rest", "a lie down", "a sit down", "put my feet up"]
    PAIN: [pain, pains, "aches and pains", "aches or pains", ache, backache, toothache,
           "stomach ache", stomachache, cramp, cramps,
           arthritis, gout, sciatica, lumbago, rheumatism, neuralgia, "bad back", "stiff neck",
           "sore throat", twinge, twinges, niggle, niggles]
    ILL: [flu, fever, temperature, cough, "a cold", infection, virus, nausea, covid,
          "runny nose"]
    HUNGRY: [hunger, appetite]
    THIRSTY: [thirst]
    SLEEPY: [snooze]
    SLEEP: [insomnia, dream, dreams, nightmare, nightmares]
    BED: [bed, bedtime]
    TOILET: [toilet, bathroom, loo, restroom, "the toilet", wee, pee]
    DIZZY: [dizziness]
    FOOD: [food, lunch, dinner, breakfast, supper, meal, snack, soup, rice, bread, sushi,
           curry, fish, meat, chicken, fruit, apple, apples, banana, bananas, vegetables,
           noodles, pasta, sandwich, cake, cakes, biscuits, cookies, pie, eggs, egg, stew,
           porridge, cereal, salad, potatoes, cheese, pizza,
           toast, jam, nuts, crisps, biscuit, cookie, scone, scones, bacon, sausage, sausages,
           beans, ham, tuna, yoghurt, yogurt, custard, strawberries, strawberry, grapes, orange,
           oranges, pear, pears, peas, carrots, chips, fries, burger, crumpet, crumpets, muffin,
           muffins, pancakes, marmalade, crackers, peanuts, raisins, omelette, popcorn, toffee,
           toffees, fudge, jelly, trifle, mints, liquorice, licorice, caramel, caramels,
           marshmallows, "ice cream", dessert, pudding]
    CHOCOLATE: [chocolate, chocolates]
    SWEETS: [sweets, candy, "sweet things", "something sweet"]
    BEVERAGE: [beer, wine, water, juice, tea, coffee, milk, cuppa, "cup of tea",
               cocoa, squash, lemonade, "hot chocolate", "cup of cocoa", "hot drink",
               "cold drink"]
    FAMILY: [family, daughter, son, grandson, granddaughter, grandchildren, grandkids,
             children, kids, husband, wife, sister, brother, mother, father, mum, mom, dad,
             niece, nephew, cousin, "son in law", "daughter in law", grandchild, baby,
             parents, grandma, grandpa, relatives]
    FRIEND: [friend, friends, neighbour, neighbor, neighbours, neighbors, "best friend",
             colleague, visitor, visitors, buddy, mate, mates]
    PET: [cat, dog, puppy, kitten, bird, parrot, pet, pets, goldfish, hamster, rabbit]
    WEATHER: [weather, rain, raining, snow, snowing, sun, sunny, sunshine, cloudy, windy,
              wind, storm, thunder, fog, foggy, forecast, umbrella, rainy, showers, frost]
    MONEY: [money, cash, pension, bills, bill, rent, prices, price, savings, debt, bank,
            wallet, purse, expensive, broke, penny, pennies, budget, salary, coins]
    HEALTH: [doctor, doctors, medicine, pills, tablets, hospital, nurse, dentist, painkiller,
             painkillers, paracetamol, aspirin,
             "blood pressure", appointment, prescription, pharmacy, clinic, checkup,
             "check up", physio, operation, injection, "blood test", health, heart]
    BODY-PART: [knee, knees, hip, hips, back, neck, shoulder, shoulders, chest, throat, teeth,
                tooth, ear, ears, eye, eyes, skin, joints, wrist, ankle, elbow, body]
    MEMORY: [memory, memories, "old days", "the old days", "back then", childhood,
             "when i was young", "when i was a child", "when i was little", "years ago",
             "long ago", "long time ago", "in my day", past, war, school,
             "younger days", youth, photo, photos, album]
    OUTING: [park, shopping, shop, shops, market, garden, church, town, supermarket, trip,
             bus, beach, "day out", drive, library, cafe, outing]
    TV: [tv, television, telly, programme, program, show, news, film, movie, films, movies,
         series, "quiz show", drama, documentary, channel]
    RADIO: [radio, wireless]
    HOBBY: [gardening, book, books, reading, crossword, puzzle, puzzles,
            drawing, sewing, chess, cards, bingo, jigsaw, flowers, plants,
            novel, magazine, newspaper, paper, hobby]
    INSTRUMENT: [piano, guitar, violin, drums, drum, harmonica, accordion, organ, trumpet,
                 flute, ukulele, banjo, saxophone, sax, cello, harp, keyboard, clarinet,
                 fiddle, recorder, trombone, bagpipes, "mouth organ"]
    DANCE: [dance, dancing]   # "can you dance?" asks what the robot can do
    MUSIC: [music, tune, tunes, concert, jazz, classical, opera, choir, beatles, sinatra,
            elvis, abba, mozart, beethoven, bach, "vera lynn", "glenn miller", "frank sinatra",
            "rock and roll", "rock n roll", pop, rock, folk, country, swing, hymns, hymn, blues,
            soul, oldies, "big band", "brass band", musicals, musical, singalong, sing-song,
            "sing along", sing-along, "sing song",
            karaoke, orchestra, band, bands, "the oldies", crooner, crooners, ballad,
            ballads, waltz, waltzes, "big bands"]
    SONG: [song, songs, lullaby, "a song"]
    STORY: [story, stories, tale, "fairy tale", "bedtime story", "story time"]
    JOKE: [joke, jokes, "something funny", riddle, laugh]
    GAME: [game, games, quiz, "game time"]
    THING: [glasses, keys, phone, remote, cup, bag, picture, clothes, present, gift, letter,
            box]
    # warm things to wear: wanting one is feeling cold ("could I have my shawl?")
    WARM-CLOTHES: [shawl, cardigan, jumper, sweater, jersey, coat, scarf, hat, gloves, slippers,
                   "woolly hat", "bed socks", "thick socks", fleece, "dressing gown"]
    NAME: [name]
    TIME: [time, clock, oclock, hour, late, early]
    DATE: [date, day, month, year, week, monday, tuesday, wednesday, thursday, friday,
           saturday, sunday, weekday, calendar]
    HOME: [house, room, flat, "my place"]
    NOISE: [noise, volume, racket]
    HEAD: [head, forehead, hair]
    HAND: [hand, hands, paw, paws, fingers]
    ARM: [arm, arms]
    FOOT: [foot, feet, leg, legs, toes]
    ABDOMEN: [tummy, belly, stomach, abdomen, tum]
    MORNING: [breakfast time]
    COMPANY: ["my own company", "own company", "for company"]
    NEED-COMPANY: ["some company", "a bit of company", "more company", "someone to talk to",
                   "somebody to talk to", "someone to talk with"]
  VERB:
    DO: [do, does, did, done, doing, make, manage, handle, makes, manages]
    TRY: [try, tried, attempt, tries]
    TOUCH: [touch, touching, touched, hold, holding, pet, petting, rub, rubbing, tickle,
            cuddle, hug, squeeze, "hug me",
            touches, holds, rubs, tickles, cuddles, hugs, squeezes]
    STROKE: [stroke, stroking, stroked, pat, patting, caress, strokes, pats]
    SHAKE-HANDS: ["shake hands", shake, "shake your hand", shakes,
                  shaking, "shaking hands", shook, "shook hands"]
    GIVE: [give, gave, giving, bring, brought, gives, brings]
    COME: [come, came, coming, visit, visited, visiting, "came over", "came round", "popped in",
           "dropped by", comes, visits]
    EAT: [eat, eating, munch, "a bite to eat", eats,
          "having my tea", "having my lunch", "having my dinner", "having my breakfast",
          "having my supper", "having lunch", "having dinner", "having breakfast",
          "having my tea now"]
    ATE: [ate, eaten, "had lunch", "had dinner", "had breakfast", "just eaten", "had my tea",
          "had my lunch", "had enough", "had plenty", "eaten enough", "eaten plenty",
          "had my breakfast", "had my dinner", "had my supper", "had supper", "had a snack",
          "had something to eat", "had a bite", "already eaten", "eaten already",
          "not long eaten", "had a sandwich", "had my meal", "had a meal",
          "had a big lunch", "had a big dinner", "had a big breakfast", "had a big meal",
          "had a good lunch", "had a good dinner", "had a good breakfast", "had a huge lunch",
          "had a late lunch", "had a late breakfast", "had a lovely lunch", "had a nice lunch",
          "had a filling lunch", "had a big tea", "had a proper meal"]
    DRINK: [drink, drank, drinking, drinks]
    SLEEP: [sleep, slept, sleeping, dozed, "fell asleep", asleep, sleeps]
    NEED-REST: [nap, naps, napping, "have a nap", "take a nap", "have a lie down"]
    GO: [go, went, gone, goes, leave, left, "go out", travel, travels]
    WALK: [walk, walked, walking, stroll, strolled, "went for a walk", walks]
    SING: [sing, sang, singing, hum, sings, hums]
    TELL: [tell, told, telling, read, recite, share]
    SAY: [say, said, saying, meant]
    HEAR: [hear, heard, catch, understand, understood, follow]
    KNOW: [know, knew, think, thought, decide]
    HELP: [help, helped, helping, assist, "help me", rescue, fell, "fallen down", "fell down",
           helps]
    CALL: [call, called, phone, phoned, ring, rang, text, email, contact, "get in touch",
           calls, phones, rings, texts]
    PLAY: [play, played, playing, plays]
    LISTEN: [listen, listening, listened, "put on", "turn on", "switch on", listens]
    REMIND: [remind, reminded, reminder, "set a reminder", "not forget", "do not forget"]
    REMEMBER: [remember, remembered, recall, "think back", reminds, remembers]
    TALK: [talk, talked, talking, chat, chatted, chatting, speak, "have a chat",
           talks, chats, speaks]
    KEEP-COMPANY: ["keep me company", "sit with me", "stay with me"]
    WATCH: [watch, watched, watching, saw, see, seen, watches]
    STOP: [stop, stopped, quit, "stop talking", "pipe down", stops]
    MISS: [miss, missed, missing, misses]
    COOK: [cook, cooked, cooking, bake, baked, baking, cooks, bakes]
    HOBBY: [knit, knitted, paint, painted, draw, drew, sew, sewed, gardened,
            planted, "did a crossword", "did a puzzle",
            knits, paints, draws, sews]
    # doing something now keeps a person from doing what is asked ("I'm knitting")
    BUSY-HOBBY: ["making the tea", "making tea", "making a cup of tea", "making a cuppa",
                 "making the dinner", "making dinner", "making lunch", "making the lunch",
                 "making my tea", "making my lunch", "making my dinner", "making breakfast",
                 "making the bed", "putting the kettle on", "cooking dinner", "cooking the dinner",
                 "cooking lunch", "doing the washing", "doing the laundry", "doing the cooking",
                 knitting, painting, "doing a puzzle", "doing the crossword",
                 "doing my crossword", "washing up", "doing the washing up", "doing the dishes",
                 hoovering, ironing, "tidying up", "doing the ironing", "in the bath"]
    WORK: [work, worked, working, job, retired, works]
    PAIN: [hurt, hurts, aches, throbbing, "is killing me", "are killing me", stings, throbs,
           smarts]
    ILL: [vomited, "threw up", "caught a cold", coughing, sneezing, "caught the flu"]
    OUTING: ["went out", "went shopping", "go shopping"]
    BE-QUIET: [hush, shush, shh, "be quiet", "keep quiet", "keep it down", "quiet down",
               "shut up"]
    AWAKE: ["got up", "woke up", "just got up", "just woke up", "up and about"]
