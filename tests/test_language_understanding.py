"""Kinds of answer the relevance-based MATCH must read as an annotator does.

Each case stands for a class of answers (an echo of the question's topic word, a term of
endearment, ...), not for one sentence: the parametrised rows vary the words of the class.
"""

from __future__ import annotations

import pytest

import empathy_rules as er
from empathy_rules import KnowledgeBase
from empathy_rules.language import answer, language


@pytest.fixture(scope="module")
def kb() -> KnowledgeBase:
    return er.load_default()


def _answer(kb: KnowledgeBase, question: str, text: str) -> tuple[str, float]:
    relevance = language(kb).vocabulary.relevance
    found = answer(kb.concepts, kb.question(question), kb.meaning(text), relevance)
    return found.attribute.value, found.confidence


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/TEMPERATURE/COLD", "Cold? No.", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "chilly? not really", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "cold? yes, a bit", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "hot no", "NEGATIVE"),
        ("QUESTION/TIRED", "Tired? Me? Never.", "NEGATIVE"),
        ("QUESTION/PAIN", "Hurt? Nope.", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "Music? Not really.", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "chocolates? oh yes", "AFFIRMATIVE"),
        # a topic clause that says more than the word still decides
        ("QUESTION/TEMPERATURE/COLD", "no, I'm freezing", "AFFIRMATIVE"),
    ],
)
def test_an_echoed_topic_word_is_not_the_answer(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    got, confidence = _answer(kb, question, text)
    assert got == expected
    if expected == "NEGATIVE":  # the echo does not disagree with the answer after it
        assert confidence >= 0.8


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/LIKE/CHOCOLATE", "no love", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "not really love", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "no love, I don't", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "no love, I'm fine", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "thanks love", "OTHERS"),
        ("REQUEST/TOUCH/HEAD", "alright love", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I love them, love", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "yes love it", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "love it", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "I love my music", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "no darling", "NEGATIVE"),
    ],
)
def test_love_as_a_term_of_endearment(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("QUESTION/LIKE/MUSIC", "my granddaughter plays the piano"),
        ("QUESTION/LIKE/MUSIC", "my husband sings in a choir"),
        ("QUESTION/SLEEPY", "my cat sleeps all day"),
        ("QUESTION/HUNGRY", "my grandson eats like a horse"),
        ("REQUEST/HOLD/HAND", "my daughter holds my hand"),
    ],
)
def test_someone_else_doing_something_does_not_answer(
    kb: KnowledgeBase, question: str, text: str
) -> None:
    assert _answer(kb, question, text)[0] == "OTHERS"


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("REQUEST/SHAKE-HANDS/ARM", "I'd like that", "AFFIRMATIVE"),
        ("REQUEST/HOLD/HAND", "I would like that very much", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "oh I'd like that", "AFFIRMATIVE"),
        ("QUESTION/SLEEPY", "I'd like to", "AFFIRMATIVE"),
        ("REQUEST/TOUCH/FOOT", "I'd like to but I can't", "NEGATIVE"),
        ("QUESTION/HUNGRY", "I'd like some soup", "AFFIRMATIVE"),
    ],
)
def test_wanting_what_is_offered_is_a_yes(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("REQUEST/TOUCH/HEAD", "I'm not going to do that"),
        ("REQUEST/PAT/ABDOMEN", "i'm not gonna pat your belly"),
        ("REQUEST/HOLD/HAND", "no I'm not going to"),
    ],
)
def test_a_negated_going_to_future_refuses(kb: KnowledgeBase, question: str, text: str) -> None:
    assert _answer(kb, question, text)[0] == "NEGATIVE"


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("QUESTION/LIKE/CHOCOLATE", "not a fan"),
        ("QUESTION/LIKE/MUSIC", "not a big fan, no"),
        ("QUESTION/LIKE/CHOCOLATE", "not really a fan"),
        ("QUESTION/LIKE/MUSIC", "I'm not much of a fan"),
    ],
)
def test_a_fan_without_a_subject_is_a_preference(
    kb: KnowledgeBase, question: str, text: str
) -> None:
    assert _answer(kb, question, text)[0] == "NEGATIVE"


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("QUESTION/TIRED", "I need a rest"),
        ("QUESTION/TIRED", "I could do with a sit down"),
        ("QUESTION/TIRED", "I'd like to put my feet up"),
        ("QUESTION/SLEEPY", "I need a lie down"),
    ],
)
def test_needing_rest_presupposes_tiredness(kb: KnowledgeBase, question: str, text: str) -> None:
    assert _answer(kb, question, text)[0] == "AFFIRMATIVE"


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("REQUEST/TOUCH/FOOT", "I'm having my tea"),
        ("REQUEST/PAT/ABDOMEN", "sorry, I'm having my lunch"),
        ("REQUEST/HOLD/HAND", "not now, I'm having breakfast"),
    ],
)
def test_being_at_a_meal_excuses_a_request(kb: KnowledgeBase, question: str, text: str) -> None:
    assert _answer(kb, question, text)[0] == "NEGATIVE"


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("REQUEST/TOUCH/FOOT", "I'm not rubbing your feet", "NEGATIVE"),
        ("REQUEST/HOLD/HAND", "I'm not holding your hand", "NEGATIVE"),
        ("REQUEST/PAT/ABDOMEN", "I'm not touching you", "NEGATIVE"),
        ("REQUEST/HOLD/HAND", "I'm holding it", "AFFIRMATIVE"),
        ("REQUEST/TOUCH/HEAD", "I'm stroking it now", "AFFIRMATIVE"),
    ],
)
def test_the_requested_action_answers_the_request(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/FEELING/LONELY", "no not lonely", "NEGATIVE"),
        ("QUESTION/HUNGRY", "nope not hungry", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "not not cold", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "I'm not not tired", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it's not not warm", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "not a cold day", "NEGATIVE"),
    ],
)
def test_negations_keep_their_scope(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/TEMPERATURE/COLD", "not very cold", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "no not really cold", "NEGATIVE"),
        ("QUESTION/HUNGRY", "I'm not that hungry", "NEGATIVE"),
        ("QUESTION/TIRED", "not all that tired", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "Music? Not really.", "NEGATIVE"),
        ("QUESTION/PAIN", "well not really", "NEGATIVE"),
        ("QUESTION/PAIN", "Not really, I'm fine", "NEGATIVE"),
        ("QUESTION/SLEEPY", "not very", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I'm not", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "not really, I love them", "AFFIRMATIVE"),
    ],
)
def test_not_really_and_not_very_negate_what_follows(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/HUNGRY", "I ate breakfast", "NEGATIVE"),
        ("QUESTION/HUNGRY", "I ate a big breakfast", "NEGATIVE"),
        ("QUESTION/HUNGRY", "could I have a biscuit", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "can I have some soup please", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "I'd like a sandwich", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "could I have a blanket", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "Can I have one?", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "can I have a cup of tea", "OTHERS"),
        ("QUESTION/LIKE/MUSIC", "I want my tea", "OTHERS"),
    ],
)
def test_food_is_what_is_eaten_or_asked_for_not_a_yes_by_itself(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/SLEEPY", "no I'd rather stay up", "NEGATIVE"),
        ("QUESTION/SLEEPY", "I'd rather stay up", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "I'd rather have a biscuit", "OTHERS"),
        ("REQUEST/TOUCH/HEAD", "I'd rather you didn't", "NEGATIVE"),
        ("REQUEST/HOLD/HAND", "I'd prefer not to", "NEGATIVE"),
    ],
)
def test_preferring_something_else_is_not_acceptance(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


def test_someone_else_adoring_something_does_not_answer(kb: KnowledgeBase) -> None:
    for text in ("my grandson adores chocolate", "my wife detests chocolate"):
        assert _answer(kb, "QUESTION/LIKE/CHOCOLATE", text)[0] == "OTHERS"


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/HUNGRY", "I've had plenty", "NEGATIVE"),
        ("QUESTION/HUNGRY", "no, I've had enough thanks", "NEGATIVE"),
        ("REQUEST/PAT/ABDOMEN", "I've eaten plenty", "NEGATIVE"),
    ],
)
def test_having_had_enough_is_not_hungry(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("QUESTION/TEMPERATURE/COLD", "I don't think I'm cold"),
        ("QUESTION/TEMPERATURE/COLD", "i dont think its cold"),
        ("QUESTION/TEMPERATURE/COLD", "I wouldn't say that it's cold"),
        ("QUESTION/LIKE/CHOCOLATE", "I don't think I like them"),
        ("QUESTION/PAIN", "I don't believe it hurts"),
        ("QUESTION/PAIN", "I don't think I have any pain"),
        ("QUESTION/TIRED", "I wouldn't say I'm tired"),
    ],
)
def test_a_negated_thought_negates_what_is_thought(
    kb: KnowledgeBase, question: str, text: str
) -> None:
    assert _answer(kb, question, text)[0] == "NEGATIVE"


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/TEMPERATURE/COLD", "hardly", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I'm hardly cold", "NEGATIVE"),
        ("QUESTION/TIRED", "far from it", "NEGATIVE"),
        ("QUESTION/PAIN", "I doubt it", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I doubt I'm cold", "NEGATIVE"),
        ("QUESTION/FEELING/LONELY", "not in the slightest", "NEGATIVE"),
        ("QUESTION/HUNGRY", "I should think not", "NEGATIVE"),
        ("QUESTION/HUNGRY", "I should say so", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "I'd say so", "AFFIRMATIVE"),
        ("QUESTION/SLEEPY", "you could say that", "AFFIRMATIVE"),
    ],
)
def test_idioms_that_answer_yes_or_no(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("REQUEST/TOUCH/HEAD", "in a bit"),
        ("REQUEST/HOLD/HAND", "hang on a sec"),
        ("REQUEST/PAT/ABDOMEN", "just a sec, love"),
        ("REQUEST/TOUCH/FOOT", "when I've finished"),
        ("REQUEST/SHAKE-HANDS/ARM", "maybe tomorrow"),
        ("QUESTION/HUNGRY", "not yet, in a bit"),
        ("REQUEST/TOUCH/HEAD", "get someone else to do it"),
    ],
)
def test_postponing_or_passing_on_a_request_declines_it(
    kb: KnowledgeBase, question: str, text: str
) -> None:
    assert _answer(kb, question, text)[0] == "NEGATIVE"


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("REQUEST/TOUCH/HEAD", "I suppose so"),
        ("REQUEST/HOLD/HAND", "I guess so, dear"),
        ("REQUEST/PAT/ABDOMEN", "if you like"),
        ("REQUEST/TOUCH/FOOT", "oh, if I must"),
        ("REQUEST/TOUCH/HEAD", "you poor love"),
        ("REQUEST/PAT/ABDOMEN", "aw, poor you"),
    ],
)
def test_reluctant_or_sympathetic_acceptance(kb: KnowledgeBase, question: str, text: str) -> None:
    assert _answer(kb, question, text)[0] == "AFFIRMATIVE"


@pytest.mark.parametrize(
    ("question", "text"),
    [
        ("QUESTION/PAIN", "never felt better"),
        ("QUESTION/TIRED", "I've never been better"),
        ("QUESTION/PAIN", "couldn't be better"),
        ("QUESTION/PAIN", "can't complain"),
        ("QUESTION/TIRED", "mustn't grumble"),
    ],
)
def test_negated_comparatives_of_wellbeing_are_comfort(
    kb: KnowledgeBase, question: str, text: str
) -> None:
    assert _answer(kb, question, text)[0] == "NEGATIVE"


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/FEELING/LONELY", "no one visits", "AFFIRMATIVE"),
        ("QUESTION/FEELING/LONELY", "nobody ever calls", "AFFIRMATIVE"),
        ("QUESTION/FEELING/LONELY", "I've got no one", "AFFIRMATIVE"),
        ("QUESTION/FEELING/LONELY", "yes, no-one comes to see me", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "no one", "OTHERS"),
    ],
)
def test_nobody_is_no_company(kb: KnowledgeBase, question: str, text: str, expected: str) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/FEELING/LONELY", "I like being on my own", "NEGATIVE"),
        ("QUESTION/FEELING/LONELY", "I don't mind being alone", "NEGATIVE"),
        ("QUESTION/FEELING/LONELY", "I enjoy my own company", "NEGATIVE"),
        ("QUESTION/FEELING/LONELY", "I've got the telly for company", "NEGATIVE"),
        ("QUESTION/FEELING/LONELY", "I miss having company", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I like being warm", "NEGATIVE"),
    ],
)
def test_being_at_ease_in_a_state_is_not_suffering_it(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/PAIN", "the tablets helped", "OTHERS"),
        ("QUESTION/PAIN", "when is the doctor coming", "OTHERS"),
        ("QUESTION/PAIN", "can I have a painkiller", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "can you get me a painkiller", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "could you bring me my tablets", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "I need my pills", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "could you get me a blanket", "AFFIRMATIVE"),
    ],
)
def test_asking_for_medicine_presupposes_pain_talking_of_it_does_not(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    "text",
    [
        "the pain's gone",
        "it's stopped hurting",
        "the pain went away",
        "my headache has gone",
        "no, the pain has eased off now",
        "my back has stopped aching",
    ],
)
def test_a_pain_that_has_gone_is_no_pain(kb: KnowledgeBase, text: str) -> None:
    assert _answer(kb, "QUESTION/PAIN", text)[0] == "NEGATIVE"


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/PAIN", "my back's been giving me gyp", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "it's been hurting since yesterday", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "I've been better", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it's been cold all day", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I've been warm since the heating came on", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it was cold yesterday", "OTHERS"),
        ("QUESTION/TEMPERATURE/COLD", "I had been cold", "OTHERS"),
    ],
)
def test_the_present_perfect_goes_on_now(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/SLEEPY", "I only just got up", "NEGATIVE"),
        ("QUESTION/SLEEPY", "not really, I just woke up", "NEGATIVE"),
        ("QUESTION/TIRED", "no, I've only just got up", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I got up", "OTHERS"),
    ],
)
def test_having_just_got_up_is_not_sleepy(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/LIKE/CHOCOLATE", "only dark chocolate", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I love white chocolate", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "not the dark ones", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "too rich for me", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "no, too sweet for me", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "too noisy", "NEGATIVE"),
        ("QUESTION/HUNGRY", "ooh yum", "AFFIRMATIVE"),
    ],
)
def test_kinds_and_excesses_of_what_is_offered(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/TEMPERATURE/HOT", "I'm baking in here", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "it's like an oven", "AFFIRMATIVE"),
        ("REQUEST/TOUCH/HEAD", "I'm baking", "NEGATIVE"),
    ],
)
def test_cooking_in_here_is_heat_baking_alone_is_busy(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    "text",
    [
        "I've not long eaten",
        "I had my breakfast",
        "I've already eaten",
        "I've had a snack",
        "I've lost my appetite",
        "no appetite",
    ],
)
def test_having_eaten_or_no_appetite_is_not_hungry(kb: KnowledgeBase, text: str) -> None:
    assert _answer(kb, "QUESTION/HUNGRY", text)[0] == "NEGATIVE"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("yeh", "AFFIRMATIVE"),
        ("yess", "AFFIRMATIVE"),
        ("mm hm", "AFFIRMATIVE"),
        ("mmhmm", "AFFIRMATIVE"),
        ("nooo", "NEGATIVE"),
        ("naw", "NEGATIVE"),
        ("nuh uh", "NEGATIVE"),
        ("nooo im fine", "NEGATIVE"),
    ],
)
def test_spoken_spellings_of_yes_and_no(kb: KnowledgeBase, text: str, expected: str) -> None:
    assert _answer(kb, "QUESTION/TEMPERATURE/COLD", text)[0] == expected


NON_ENGLISH = [
    "ja",
    "nein",
    "bitte",
    "Ja, bitte",
    "Nein danke",
    "ja gerne",
    "Mir ist kalt",
    "oui",
    "non merci",
    "J'ai froid",
    "sí, un poco",
    "Tengo frío",
    "no grazie",
    "ho fame",
    "はい",
    "いいえ",
    "寒い",
    "ik heb het koud",
]


@pytest.mark.parametrize("text", NON_ENGLISH)
def test_other_languages_are_never_a_confident_yes_or_no(kb: KnowledgeBase, text: str) -> None:
    for question in kb.questions:
        got, confidence = _answer(kb, question, text)
        assert got not in ("AFFIRMATIVE", "NEGATIVE") or confidence < 0.8, (question, got)


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/LIKE/CHOCOLATE", "I love zorbleberries", "OTHERS"),
        ("QUESTION/LIKE/MUSIC", "I like quibbling", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "I don't like blorps", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "I love them", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I like chocolate ice cream", "AFFIRMATIVE"),
    ],
)
def test_liking_something_unknown_is_not_liking_the_topic(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/LIKE/CHOCOLATE", "I love toffee", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "I love ice cream", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "I love sweets", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "no, I don't like sweet things", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "I'd like a hot chocolate", "OTHERS"),
        ("QUESTION/HUNGRY", "could I have some toast", "AFFIRMATIVE"),
    ],
)
def test_other_foods_are_other_things(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("I love Elvis", "AFFIRMATIVE"),
        ("I like a bit of Mozart", "AFFIRMATIVE"),
        ("I love a good sing-song", "AFFIRMATIVE"),
        ("I don't like pop", "NEGATIVE"),
    ],
)
def test_kinds_of_music_answer_the_music_question(
    kb: KnowledgeBase, text: str, expected: str
) -> None:
    assert _answer(kb, "QUESTION/LIKE/MUSIC", text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/TEMPERATURE/COLD", "it's getting colder", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it's warmer today", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "it's cooler now", "NEGATIVE"),
        ("QUESTION/SLEEPY", "I'm getting sleepier", "AFFIRMATIVE"),
        # comparatives of feelings
        ("QUESTION/FEELING/LONELY", "no, I feel much happier these days", "NEGATIVE"),
        ("QUESTION/FEELING/LONELY", "I used to be, but I'm cheerier now", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I'm cosier now, thanks", "NEGATIVE"),
    ],
)
def test_comparatives_of_states(kb: KnowledgeBase, question: str, text: str, expected: str) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("REQUEST/SHAKE-HANDS/ARM", "here's my hand", "AFFIRMATIVE"),
        ("REQUEST/HOLD/HAND", "give me your hand then", "AFFIRMATIVE"),
        ("REQUEST/SHAKE-HANDS/ARM", "let's be friends", "AFFIRMATIVE"),
        ("REQUEST/SHAKE-HANDS/ARM", "I'm not shaking hands with a robot", "NEGATIVE"),
    ],
)
def test_offering_a_hand_and_declining_to_shake(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("I don't nap", "NEGATIVE"),
        ("I never nap in the day", "NEGATIVE"),
        ("I could nod off", "AFFIRMATIVE"),
        ("I can't keep my eyes open", "AFFIRMATIVE"),
        ("I'd like a nap", "AFFIRMATIVE"),
    ],
)
def test_napping_answers_the_nap_question(kb: KnowledgeBase, text: str, expected: str) -> None:
    assert _answer(kb, "QUESTION/SLEEPY", text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # asking the robot the same thing back is not an answer
        ("QUESTION/TEMPERATURE/COLD", "why, are you cold?", "OTHERS"),
        ("QUESTION/TEMPERATURE/COLD", "are you", "OTHERS"),
        ("QUESTION/TIRED", "are you tired yourself", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "do you like them?", "OTHERS"),
        ("QUESTION/PAIN", "does it hurt?", "OTHERS"),
        ("QUESTION/TEMPERATURE/HOT", "is it hot in here?", "OTHERS"),
        ("QUESTION/HUNGRY", "what about you?", "OTHERS"),
        ("REQUEST/TOUCH/HEAD", "why?", "OTHERS"),
        # a one-word echo or tag marked as a question only asks; the rest answers
        ("QUESTION/TEMPERATURE/COLD", "Cold?", "OTHERS"),
        ("REQUEST/HOLD/HAND", "in a minute, okay?", "NEGATIVE"),
        ("REQUEST/PAT/ABDOMEN", "later, alright?", "NEGATIVE"),
        ("QUESTION/HUNGRY", "yes, what's for tea?", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I'm freezing, aren't you?", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it's nippy, isn't it", "AFFIRMATIVE"),
        # a request presupposes the answer, and an asked yes is still a yes
        ("QUESTION/TEMPERATURE/COLD", "could you put the heater on?", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "can you switch the fan on?", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "would you open the window?", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "why not?", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "who wouldn't?", "AFFIRMATIVE"),
    ],
)
def test_questions_back_to_the_robot_do_not_answer(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # a concession after an explicit yes/no qualifies it, whatever the concession says
        ("QUESTION/LIKE/CHOCOLATE", "yes, although they're bad for me", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "Yes, though my dentist says I mustn't.", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "yes, though not as cold as yesterday", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "no, mind you I could do with a nap", "NEGATIVE"),
        ("QUESTION/HUNGRY", "no, although a biscuit would be nice", "NEGATIVE"),
        ("QUESTION/PAIN", "yes, though it isn't too bad today", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "yes, even though I can't sing", "AFFIRMATIVE"),
        # without an explicit answer before it, the later clause still answers
        ("QUESTION/TEMPERATURE/COLD", "I was chilly earlier, though I'm warm now", "NEGATIVE"),
        # "but" is a contrast, not a concession: the later, present clause answers
        ("QUESTION/TEMPERATURE/HOT", "it was hot at noon but it's cool now", "NEGATIVE"),
    ],
)
def test_a_concession_qualifies_an_explicit_answer(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # "no" before a comma or a concession is the answer, not "no tea" / "no pain"
        ("QUESTION/HUNGRY", "no, soup is for lunch", "NEGATIVE"),
        ("QUESTION/PAIN", "no, headaches are rare for me", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I'm quite warm, love", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "love em", "AFFIRMATIVE"),
    ],
)
def test_a_boundary_is_an_edge_for_choosing_a_sense(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # a vowel too many in a longer word is a typo; a consonant too many is another word
        ("QUESTION/TIRED", "i'm exhuasted", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "yes, exhausated", "AFFIRMATIVE"),
        ("QUESTION/SLEEPY", "a bit sleepey", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it's freezeing", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "i'm starvieng", "AFFIRMATIVE"),
    ],
)
def test_an_extra_vowel_is_a_misspelling(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


def test_an_extra_consonant_is_not_corrected(kb: KnowledgeBase) -> None:
    # "barking" is one letter more than "baking" (busy with cooking): not a misspelling
    assert kb.meaning("barking").corrected == 0
    assert kb.meaning("hungery").corrected == 1


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # speech-recognition text: no comma after "no", drawn-out sounds, British words
        ("QUESTION/TEMPERATURE/COLD", "no the fire is on", "NEGATIVE"),
        ("QUESTION/PAIN", "no the pain has gone", "NEGATIVE"),
        ("REQUEST/HOLD/HAND", "no the kettle is boiling", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "brrrr", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "i'm perished", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "no it's perishing", "NEGATIVE"),
    ],
)
def test_speech_recognition_and_british_words(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # "not fond of", "not crazy about" are dislikes; idioms of annoyance too
        ("QUESTION/LIKE/CHOCOLATE", "I'm not fond of sweet things", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "i'm not crazy about it", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "it drives me up the wall", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "I can't abide it", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I can't bear them", "NEGATIVE"),
        # "I'd love that/it" accepts; "I could murder a ..." wants
        ("QUESTION/LIKE/MUSIC", "oh I'd love it", "AFFIRMATIVE"),
        ("REQUEST/HOLD/HAND", "I'd love that", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "I could murder a sandwich", "AFFIRMATIVE"),
    ],
)
def test_dislike_idioms_and_acceptances(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # a comparison with the past is about now
        ("QUESTION/TEMPERATURE/COLD", "it's chillier than yesterday", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "more tired than usual", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "my knee hurts more than before", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "hotter than last night", "AFFIRMATIVE"),
        # the past on its own still does not answer about now
        ("QUESTION/TEMPERATURE/COLD", "it was cold yesterday", "OTHERS"),
    ],
)
def test_a_comparison_with_the_past_is_about_now(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # a state too strong to do it is an excuse to a request, and still the state itself
        ("REQUEST/PAT/ABDOMEN", "sorry, I'm too worn out", "NEGATIVE"),
        ("REQUEST/TOUCH/FOOT", "i'm too stiff to bend down today", "NEGATIVE"),
        ("REQUEST/SHAKE-HANDS/ARM", "not now, I'm too poorly", "NEGATIVE"),
        ("REQUEST/TOUCH/HEAD", "I'm not up to it, dear", "NEGATIVE"),
        ("QUESTION/TIRED", "I'm too tired to think", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "my back is too sore", "AFFIRMATIVE"),
        # having eaten a (big, late, good) meal is not hungry
        ("QUESTION/HUNGRY", "no I had a late breakfast", "NEGATIVE"),
        ("QUESTION/HUNGRY", "I had a good dinner", "NEGATIVE"),
        # wanting company presupposes loneliness; asking to be kept company too
        ("QUESTION/FEELING/LONELY", "I'd like someone to talk to", "AFFIRMATIVE"),
        ("QUESTION/FEELING/LONELY", "will you sit with me for a while?", "AFFIRMATIVE"),
        ("QUESTION/FEELING/LONELY", "can you keep me company", "AFFIRMATIVE"),
        # "not too bad" is a comfort state; "take my hand" an offer
        ("QUESTION/TEMPERATURE/HOT", "not so bad thanks", "NEGATIVE"),
        ("REQUEST/HOLD/HAND", "there, take my hand", "AFFIRMATIVE"),
    ],
)
def test_excuses_meals_company_and_offers(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # a question back answers only through a need it asks for, not a state it asks about
        ("QUESTION/TEMPERATURE/COLD", "could I have another blanket?", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "can I have a lie down?", "AFFIRMATIVE"),
        ("REQUEST/PAT/ABDOMEN", "have you eaten too much?", "OTHERS"),
        ("QUESTION/TEMPERATURE/COLD", "are you comfortable?", "OTHERS"),
        # hesitations alone are nothing
        ("QUESTION/HUNGRY", "uhm", "NOTHING"),
        ("QUESTION/TIRED", "ehm...", "NOTHING"),
    ],
)
def test_a_question_back_answers_only_through_a_need(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # ellipsis: "I don't" / "I do" stands for the question's own verb phrase
        ("QUESTION/LIKE/MUSIC", "my husband likes it but I don't", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "the kids love them, but I don't", "NEGATIVE"),
        ("QUESTION/FEELING/LONELY", "I don't.", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "my wife doesn't but I do", "AFFIRMATIVE"),
        ("QUESTION/FEELING/LONELY", "I do, yes", "AFFIRMATIVE"),
        # a question back that starts with "have"
        ("QUESTION/LIKE/CHOCOLATE", "have you tried them?", "OTHERS"),
    ],
)
def test_ellipsis_and_auxiliary_answers(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    "text", ["I'm not in the mood", "sorry, I'm busy", "not now, I'm too tired", "I'm on the phone"]
)
def test_an_excuse_declines_the_music_invitation(kb: KnowledgeBase, text: str) -> None:
    assert _answer(kb, "QUESTION/LIKE/MUSIC", text)[0] == "NEGATIVE"


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # colloquial, British and American words for the states and needs
        ("QUESTION/TEMPERATURE/COLD", "my teeth are chattering", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "can you turn the heat up", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "yeah could you put the air con on", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "it's a real scorcher today", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "i'm zonked", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "I'm on my last legs", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "no, I'm fighting fit", "NEGATIVE"),
        ("QUESTION/SLEEPY", "no, bright eyed and raring to go", "NEGATIVE"),
        ("QUESTION/PAIN", "there's a twinge in my knee", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "my hip's giving me grief", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "my tummy is grumbling", "AFFIRMATIVE"),
        ("QUESTION/FEELING/LONELY", "I'm on my lonesome most days", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "I'm mad about it", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "tell me about it", "AFFIRMATIVE"),
        ("REQUEST/TOUCH/HEAD", "no bother", "AFFIRMATIVE"),
        ("REQUEST/HOLD/HAND", "by all means", "AFFIRMATIVE"),
        ("REQUEST/HOLD/HAND", "sorry, my hands are shaking", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "yes and no", "OTHERS"),
    ],
)
def test_colloquial_and_regional_words(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # doing something now is an excuse; putting it off, even as a question, is a no
        ("REQUEST/HOLD/HAND", "not now, I'm washing up", "NEGATIVE"),
        ("REQUEST/PAT/ABDOMEN", "I'm doing the ironing", "NEGATIVE"),
        ("REQUEST/TOUCH/FOOT", "can that wait?", "NEGATIVE"),
        ("REQUEST/SHAKE-HANDS/ARM", "later?", "NEGATIVE"),
        ("REQUEST/TOUCH/HEAD", "give me a moment", "NEGATIVE"),
        ("REQUEST/PAT/ABDOMEN", "oh don't be daft", "NEGATIVE"),
        # a busy person is not lonely; allergies are no to liking; wrapped up is comfort
        ("QUESTION/FEELING/LONELY", "no, I keep myself busy", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I'm allergic, sadly", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it's chilly out but I'm snug", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "no, I'm bundled up and cosy", "NEGATIVE"),
        ("QUESTION/HUNGRY", "nothing for me, thank you", "NEGATIVE"),
    ],
)
def test_busy_postponed_and_declined(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # "never" before a verb is a habitual no; having not eaten is hunger
        ("QUESTION/TEMPERATURE/COLD", "I never feel the cold, me", "NEGATIVE"),
        ("QUESTION/TIRED", "I never get tired", "NEGATIVE"),
        ("QUESTION/HUNGRY", "I haven't eaten since breakfast", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "no, I can't face food today", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I can't feel my toes", "AFFIRMATIVE"),
        ("QUESTION/FEELING/LONELY", "I haven't got anyone now", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I never touch the stuff", "NEGATIVE"),
        # indifference is neither
        ("QUESTION/LIKE/MUSIC", "I can take it or leave it", "OTHERS"),
    ],
)
def test_habitual_negation_and_indirect_states(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # rambling speech-recognition text: "and now" starts the part that answers now
        ("QUESTION/TIRED", "no I had forty winks earlier and now I feel grand", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it was nippy first thing and now it's lovely", "NEGATIVE"),
        # negation raised over "think" with a demonstrative; a bad idea is a no
        ("REQUEST/PAT/ABDOMEN", "no I don't think that's a good idea", "NEGATIVE"),
        ("REQUEST/HOLD/HAND", "that's not a very good idea", "NEGATIVE"),
        # past habits of liking: "never cared for it"
        ("QUESTION/LIKE/MUSIC", "I never really cared for it myself", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I didn't care for them", "NEGATIVE"),
    ],
)
def test_rambling_answers_and_raised_negation(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # a word before the topic noun does not make the clause about something else
        ("QUESTION/LIKE/MUSIC", "I hate loud music", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "I love quiet music", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I hate milk chocolate", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I don't like milk chocolate", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "I love chocolate cake", "AFFIRMATIVE"),
        # another thing alone still is another thing
        ("QUESTION/LIKE/CHOCOLATE", "I hate music", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "I don't like tea", "OTHERS"),
    ],
)
def test_a_modifier_before_the_topic_keeps_the_topic(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/TEMPERATURE/COLD", "could you shut that door", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "would you open that window", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "oh I love a good old sing along", "AFFIRMATIVE"),
    ],
)
def test_demonstratives_and_intensifiers_in_phrases(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # evaluating the thing asked about: "they" can be the chocolates, in a state
        ("QUESTION/LIKE/CHOCOLATE", "they're scrumptious", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "ooh, delicious", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "they are revolting", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "yuck", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "they're far too rich", "NEGATIVE"),
        # ... but people who like them are still someone else
        ("QUESTION/LIKE/CHOCOLATE", "they love them", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "she adores them", "OTHERS"),
        # and "they" are other people for the other questions
        ("QUESTION/TEMPERATURE/COLD", "they're freezing", "OTHERS"),
    ],
)
def test_evaluating_the_thing_asked_about(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # emphatic "do": a clause with its subject, not loose words
        ("QUESTION/LIKE/MUSIC", "oh i do love a bit of music", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "my son does like chocolate", "OTHERS"),
        ("QUESTION/FEELING/LONELY", "my sister does get lonely", "OTHERS"),
        ("QUESTION/FEELING/LONELY", "i do get lonely in the evenings", "AFFIRMATIVE"),
        ("QUESTION/FEELING/LONELY", "i do miss my husband", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "my wife does feel the heat", "OTHERS"),
    ],
)
def test_emphatic_do(kb: KnowledgeBase, question: str, text: str, expected: str) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text"),
    [
        # questions back without a question mark: "do you get ...", "does your X ..."
        ("QUESTION/TEMPERATURE/COLD", "do you ever get cold"),
        ("QUESTION/TIRED", "do you get tired"),
        ("QUESTION/PAIN", "does your tummy hurt"),
        ("QUESTION/PAIN", "is your head sore"),
        ("QUESTION/TEMPERATURE/COLD", "are your hands cold"),
    ],
)
def test_questions_back_about_the_robot(kb: KnowledgeBase, question: str, text: str) -> None:
    assert _answer(kb, question, text)[0] == "OTHERS"


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # the topic word said after the explicit answer only echoes the question
        ("QUESTION/LIKE/MUSIC", "not really a music person", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "not much of a chocolate eater", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "no, sweets", "NEGATIVE"),
        # tired and sleepy answer each other
        ("QUESTION/SLEEPY", "no i'm not tired at all", "NEGATIVE"),
        ("QUESTION/SLEEPY", "i'm not tired", "NEGATIVE"),
        ("QUESTION/SLEEPY", "i'm ever so tired", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "i feel a bit sleepy", "AFFIRMATIVE"),
    ],
)
def test_an_echo_after_the_answer_and_tired_for_sleepy(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    got, confidence = _answer(kb, question, text)
    assert got == expected
    if text.startswith("no"):  # the echo does not disagree with the answer before it
        assert confidence >= 0.8


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # "and" / "so" start a clause of their own: the past part before it does not take
        # the present answer with it, and a time word stays with the clause it ends
        ("QUESTION/TIRED", "i walked to the shops this morning so i am worn out", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "i used to play the piano and i still love music", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "i was starving earlier and i had some toast", "NEGATIVE"),
        # having had some food is having eaten; what has been on is on
        ("QUESTION/HUNGRY", "i have had some cake thanks", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "no the fire's been on", "NEGATIVE"),
        # a filler inside a fixed phrase does not break it
        ("REQUEST/HOLD/HAND", "my hands are all wet", "NEGATIVE"),
        ("REQUEST/SHAKE-HANDS/ARM", "sorry my hands are all dirty", "NEGATIVE"),
        # "especially" starts an afterthought
        ("QUESTION/LIKE/CHOCOLATE", "i do especially the ones with nuts", "AFFIRMATIVE"),
    ],
)
def test_joined_clauses_fillers_in_phrases_and_having_eaten(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # regional and older words and idioms
        ("QUESTION/TEMPERATURE/COLD", "it's draughty in this room", "AFFIRMATIVE"),
        ("QUESTION/SLEEPY", "i feel a bit dozy", "AFFIRMATIVE"),
        ("QUESTION/SLEEPY", "my eyelids are heavy", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "i'm washed out", "AFFIRMATIVE"),
        ("QUESTION/PAIN", "no aches and pains", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "i have a sweet tooth", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "i've gone off them", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "i don't much care for chocolate", "NEGATIVE"),
        ("QUESTION/FEELING/LONELY", "i miss my late wife", "AFFIRMATIVE"),
        # busy, postponing and accepting in everyday words
        ("REQUEST/TOUCH/FOOT", "i'm making the dinner", "NEGATIVE"),
        ("REQUEST/TOUCH/HEAD", "you will have to wait", "NEGATIVE"),
        ("REQUEST/SHAKE-HANDS/ARM", "give us your arm", "AFFIRMATIVE"),
        # speech recognition's "know" for "no", first in the answer; the verb elsewhere
        ("QUESTION/HUNGRY", "know thank you", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "know it's fine", "NEGATIVE"),
        ("QUESTION/TIRED", "i don't know", "OTHERS"),
    ],
)
def test_regional_words_and_a_misheard_no(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # a preference with a known object is finished: words nobody knows after it only
        # lower the confidence
        ("QUESTION/LIKE/CHOCOLATE", "i like chocolate truffles", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "i hate music videos", "NEGATIVE"),
        # ... but with no known object it still answers nothing
        ("QUESTION/LIKE/CHOCOLATE", "i love marmite", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "i'm partial to marmite", "OTHERS"),
    ],
)
def test_a_known_object_finishes_a_preference(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # the reason first, then "so yes" / "so no": the reason's time word stays with it
        ("QUESTION/TIRED", "i slept badly last night so yes", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "i've just eaten so no", "NEGATIVE"),
        # what came on is on
        ("QUESTION/TEMPERATURE/COLD", "i was freezing but then the heating came on", "NEGATIVE"),
        # "I could sleep" wants sleep; "I couldn't sleep" is how one slept
        ("QUESTION/SLEEPY", "i could sleep all day", "AFFIRMATIVE"),
        ("QUESTION/SLEEPY", "i couldn't sleep", "OTHERS"),
        # acceptances and a hypothetical feeling as an excuse (not "I would ..." accepting)
        ("REQUEST/HOLD/HAND", "come on then", "AFFIRMATIVE"),
        ("REQUEST/PAT/ABDOMEN", "seeing as you asked", "AFFIRMATIVE"),
        ("REQUEST/SHAKE-HANDS/ARM", "i'd feel daft", "NEGATIVE"),
        ("REQUEST/TOUCH/HEAD", "i would feel stupid", "NEGATIVE"),
        # Scottish; prepositions of time are not unknown words
        ("QUESTION/TIRED", "i'm puggled", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "i enjoy music until bedtime", "AFFIRMATIVE"),
    ],
)
def test_reasons_before_the_answer_acceptances_and_excuses(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # litotes: a negation raised over "say" ("I can't say I am" is "I'm not")
        ("QUESTION/TEMPERATURE/COLD", "i can't say that i am", "NEGATIVE"),
        ("QUESTION/LIKE/MUSIC", "can't say i like it", "NEGATIVE"),
        ("QUESTION/PAIN", "i cannot say it is", "NEGATIVE"),
        ("REQUEST/HOLD/HAND", "i can't say i want to", "NEGATIVE"),
        # wishing it were warmer / cooler
        ("QUESTION/TEMPERATURE/COLD", "it could be a little warmer", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "it could be a bit cooler in here", "AFFIRMATIVE"),
        # American and Australian idiom; "no worries" is a yes only to a request
        ("QUESTION/HUNGRY", "no i'm all set", "NEGATIVE"),
        ("QUESTION/TIRED", "i reckon so", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "betcha", "AFFIRMATIVE"),
        ("REQUEST/PAT/ABDOMEN", "no worries at all", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "no worries", "OTHERS"),
        ("REQUEST/SHAKE-HANDS/ARM", "hiya", "AFFIRMATIVE"),
        # states in older people's words
        ("QUESTION/TIRED", "my legs are like lead", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "no i could run a marathon today", "NEGATIVE"),
        ("QUESTION/SLEEPY", "i fancy a kip", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "my tummy is empty", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "i'm chock full", "NEGATIVE"),
        ("QUESTION/PAIN", "my sciatica is flaring up", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "i love the old ballads", "AFFIRMATIVE"),
    ],
)
def test_litotes_wishes_and_american_and_australian_idiom(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # an answer word ends its clause: "yes is there any ..." is a yes, then a question
        ("QUESTION/HUNGRY", "yes is there any cake", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "yes is it jazz", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "no is it lunchtime already", "NEGATIVE"),
    ],
)
def test_an_answer_word_ends_its_clause(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # everyday words of batch 9's kinds, in other words
        ("QUESTION/TEMPERATURE/COLD", "my hands are like icicles", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "i'm baking", "AFFIRMATIVE"),
        ("REQUEST/TOUCH/HEAD", "i'm baking a cake", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "i feel a bit clammy", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "i've been run off my feet", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "i like the crunchy ones", "AFFIRMATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "they're ever so creamy", "AFFIRMATIVE"),
        ("QUESTION/LIKE/MUSIC", "i always have the wireless on", "AFFIRMATIVE"),
        # "here" alone offers; elsewhere it is a filler
        ("REQUEST/SHAKE-HANDS/ARM", "here", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it's cold in here", "AFFIRMATIVE"),
    ],
)
def test_everyday_states_flavours_and_offers(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # "fine" alone agrees to a request, and is at ease to a discomfort question
        ("REQUEST/TOUCH/FOOT", "fine", "AFFIRMATIVE"),
        ("REQUEST/SHAKE-HANDS/ARM", "oh fine", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "fine", "NEGATIVE"),
        ("QUESTION/TIRED", "oh fine", "NEGATIVE"),
        # "I'm fine" to a request is not an acceptance
        ("REQUEST/TOUCH/FOOT", "i'm fine", "OTHERS"),
    ],
)
def test_fine_alone(kb: KnowledgeBase, question: str, text: str, expected: str) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # the rewrites that start a clause or drop a filler keep fixed phrases whole
        ("QUESTION/TEMPERATURE/COLD", "me and my husband are both cold", "AFFIRMATIVE"),
        ("QUESTION/HUNGRY", "i'm all right", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it's all right thanks", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "no i've got my slippers and my blanket", "NEGATIVE"),
        # "here" alone answers only a request; "baking" alone is hot, or busy to a request
        ("QUESTION/HUNGRY", "here", "OTHERS"),
        ("QUESTION/TEMPERATURE/HOT", "i'm baking", "AFFIRMATIVE"),
        ("REQUEST/PAT/ABDOMEN", "sorry i'm baking", "NEGATIVE"),
    ],
)
def test_joining_rewrites_keep_phrases_and_senses_by_question(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # "this morning" is about now unless the verb is past
        ("QUESTION/TEMPERATURE/COLD", "i'm a bit nippy this morning", "AFFIRMATIVE"),
        ("QUESTION/TIRED", "i feel worn out this afternoon", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "i was freezing this morning", "OTHERS"),
        ("QUESTION/HUNGRY", "i ate this morning", "NEGATIVE"),
        # a state that has gone is over
        ("QUESTION/PAIN", "my knee hurt earlier but it has passed", "NEGATIVE"),
        ("QUESTION/TIRED", "i was tired after lunch but it went away", "NEGATIVE"),
    ],
)
def test_this_morning_is_now_and_a_state_gone_is_over(
    kb: KnowledgeBase, question: str, text: str, expected: str
) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # wanting something warm to wear is feeling cold; wearing it answers nothing alone
        ("QUESTION/TEMPERATURE/COLD", "can i have my cardigan please", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "i want my woolly hat", "AFFIRMATIVE"),
        ("QUESTION/TEMPERATURE/HOT", "i could do with a sweater", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "i don't need my scarf", "OTHERS"),
        ("QUESTION/LIKE/CHOCOLATE", "i want my slippers", "OTHERS"),
    ],
)
def test_wanting_warm_clothes(kb: KnowledgeBase, question: str, text: str, expected: str) -> None:
    assert _answer(kb, question, text)[0] == expected


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        # "exactly!" agrees; inside a question back it only intensifies
        ("REQUEST/SHAKE-HANDS/ARM", "who are you exactly", "OTHERS"),
        ("QUESTION/TEMPERATURE/COLD", "what is it exactly", "OTHERS"),
        ("QUESTION/TEMPERATURE/COLD", "exactly", "AFFIRMATIVE"),
    ],
)
def test_exactly_alone_agrees(kb: KnowledgeBase, question: str, text: str, expected: str) -> None:
    assert _answer(kb, question, text)[0] == expected
