kind: conditional-questions
version: 1
description: Conditional questions a companion robot asks, beyond the paper's two (Table 10 and everyday
  ones).
defaults:
  answer_window: 10.0
questions:
  REQUEST/SHAKE-HANDS/ARM:
    description: 'Table 10''s first interaction component: a touch request on the arm (the hands are part
      of it).'
    speech:
    - Hey, touch my arm and let's shake hands.
    - Shall we shake hands? Touch my arm.
    - Let's be friends. Will you shake my hand?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    - TOUCHED
    - MIS-TOUCHED
    - NON-TOUCHED
    touch: ARM
    priority: PAPER-TABLE-2
    reply:
      AFFIRMATIVE: Thank you! Let's be good friends!
      NEGATIVE: Oh, you don't want to shake hands? Maybe next time.
      NOTHING: Did you hear me? I'd like to shake hands.
      OTHERS: Will you shake hands with me, though?
    cells:
      AFFIRMATIVE:
        TOUCHED:
          action: Thank you! Let's be good friends!
        MIS-TOUCHED:
          action: That is my {touched}, but thank you for trying!
        NON-TOUCHED: {}
      NOTHING:
        TOUCHED:
          action: Thank you! Let's be good friends!
        MIS-TOUCHED:
          action: That is my {touched}, not my arm, but I'm happy.
        NON-TOUCHED: {}
      NEGATIVE:
        TOUCHED:
          action: You shook my hand anyway. Let's be good friends!
        MIS-TOUCHED:
          action: You touched my {touched}. I knew you are kind.
        NON-TOUCHED: {}
      OTHERS:
        TOUCHED:
          action: Thank you for the handshake! Let's be good friends!
        MIS-TOUCHED:
          action: You touch my {touched}, and that makes me happy.
        NON-TOUCHED: {}
  QUESTION/LIKE/CHOCOLATE:
    description: Table 10's second interaction component.
    speech:
    - Do you like chocolates?
    - Are you fond of chocolate?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    reply:
      AFFIRMATIVE: Chocolates are delicious.
      NEGATIVE: I see. Maybe you like other sweets better.
      NOTHING: Oh, you might not hear. Do you like chocolates?
      OTHERS:
      - text: Let's talk about chocolate another time.
        gir: true
  REQUEST/PAT/ABDOMEN:
    description: A touch request on the abdomen sensor.
    speech:
    - Would you pat my belly?
    - My tummy feels funny. Please pat my belly.
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    - TOUCHED
    - MIS-TOUCHED
    - NON-TOUCHED
    touch: ABDOMEN
    priority: PAPER-TABLE-2
    reply:
      AFFIRMATIVE: Thank you, that is so kind.
      NEGATIVE: Oh. Don't you want to pat me? I'm a little sad.
      NOTHING: Did you hear me? Please pat my belly.
      OTHERS: You don't feel like patting me, do you?
    cells:
      AFFIRMATIVE:
        TOUCHED:
          action: Thank you, my tummy feels better already.
        MIS-TOUCHED:
          action: That is my {touched}, but thank you for trying.
        NON-TOUCHED: {}
      NOTHING:
        TOUCHED:
          action: Ah, that feels nice. Thank you.
        MIS-TOUCHED:
          action: That is my {touched}, not my belly, but I'm happy.
        NON-TOUCHED: {}
      NEGATIVE:
        TOUCHED:
          action: You patted me anyway. I'm happy.
        MIS-TOUCHED:
          action: You touched my {touched}. I knew you are sweet.
        NON-TOUCHED: {}
      OTHERS:
        TOUCHED:
          action: My tummy feels better because you patted me.
        MIS-TOUCHED:
          action: You touch my {touched}, but you make me happy.
        NON-TOUCHED: {}
  REQUEST/HOLD/HAND:
    description: 'A touch request on either hand: LEFT-HAND and RIGHT-HAND are both HAND, so either is
      TOUCHED.'
    speech:
    - Will you hold my hand?
    - I feel a bit lonely. Would you hold my hand?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    - TOUCHED
    - MIS-TOUCHED
    - NON-TOUCHED
    touch: HAND
    priority: PAPER-TABLE-2
    reply:
      AFFIRMATIVE: Thank you. I feel safe with you.
      NEGATIVE: That's all right. I'm here if you change your mind.
      NOTHING: Oh, you might not hear. Will you hold my hand?
      OTHERS: You don't feel like holding my hand, do you?
    cells:
      AFFIRMATIVE:
        TOUCHED:
          action: Your hand is warm. Thank you.
        MIS-TOUCHED:
          action: That is my {touched}, but thank you for trying.
        NON-TOUCHED: {}
      NOTHING:
        TOUCHED:
          action: Thank you for holding my hand.
        MIS-TOUCHED:
          action: That is my {touched}, not my hand, but I'm happy.
        NON-TOUCHED: {}
      NEGATIVE:
        TOUCHED:
          action: You held my hand anyway. I'm happy.
        MIS-TOUCHED:
          action: You touched my {touched}. I knew you are kind.
        NON-TOUCHED: {}
      OTHERS:
        TOUCHED:
          action: I feel better because you held my hand.
        MIS-TOUCHED:
          action: You touch my {touched}, but you make me happy.
        NON-TOUCHED: {}
  REQUEST/TOUCH/FOOT:
    description: A touch request on either foot sensor.
    speech:
    - My feet are cold. Would you rub my feet?
    - Could you warm my feet a little?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    - TOUCHED
    - MIS-TOUCHED
    - NON-TOUCHED
    touch: FOOT
    priority: PAPER-TABLE-2
    reply:
      AFFIRMATIVE: Thank you. My feet will be warm soon.
      NEGATIVE: Don't you want to touch my feet? All right.
      NOTHING: Oh, you might not hear. Would you rub my feet?
      OTHERS: You don't feel like touching my feet, do you?
    cells:
      AFFIRMATIVE:
        TOUCHED:
          action: Thank you, my feet feel warm now.
        MIS-TOUCHED:
          action: That is my {touched}, but thank you for trying.
        NON-TOUCHED: {}
      NOTHING:
        TOUCHED:
          action: Ah, my feet are warmer. Thank you.
        MIS-TOUCHED:
          action: That is my {touched}, not my feet, but I'm happy.
        NON-TOUCHED: {}
      NEGATIVE:
        TOUCHED:
          action: You warmed my feet anyway. I'm happy.
        MIS-TOUCHED:
          action: You touched my {touched}. I knew you are sweet.
        NON-TOUCHED: {}
      OTHERS:
        TOUCHED:
          action: My feet are warm because you touched them.
        MIS-TOUCHED:
          action: You touch my {touched}, but you make me happy.
        NON-TOUCHED: {}
  QUESTION/HUNGRY:
    description: Whether the person is hungry; FULL contrasts HUNGRY.
    speech:
    - Are you hungry?
    - Would you like something to eat?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    reply:
      AFFIRMATIVE: Let's have something to eat. What would you like?
      NEGATIVE: Good, you had enough to eat.
      NOTHING: Oh, you might not hear. Are you hungry?
      OTHERS:
      - text: Eating well is very important.
        gir: true
  QUESTION/TIRED:
    description: Whether the person is tired.
    speech:
    - Are you tired?
    - You look tired. Are you?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    reply:
      AFFIRMATIVE: Please have a rest. I will be quiet.
      NEGATIVE: I'm glad you have energy today.
      NOTHING: Oh, you might not hear. Are you tired?
      OTHERS:
      - text: Resting is very important.
        gir: true
  QUESTION/SLEEPY:
    description: Whether the person is sleepy.
    speech:
    - Are you sleepy?
    - Would you like to take a nap?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    reply:
      AFFIRMATIVE: A little nap would do you good.
      NEGATIVE: Then let's talk a little longer.
      NOTHING: Oh, you might not hear. Are you sleepy?
      OTHERS:
      - text: Sleeping well is very important.
        gir: true
  QUESTION/TEMPERATURE/HOT:
    description: 'The contrast of the paper''s cold question: COLD answers are NEGATIVE here.'
    speech:
    - Is it too hot for you?
    - Are you feeling hot?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    reply:
      AFFIRMATIVE:
      - when:
        - FEEL
        - HOT
        text: Shall I open the window?
      - Let's drink some water.
      NEGATIVE: Good, it is comfortable then.
      NOTHING: Oh, you might not hear. Is it too hot?
      OTHERS:
      - text: Please tell me if it gets too hot.
        gir: true
  QUESTION/FEELING/LONELY:
    description: Whether the person feels lonely.
    speech:
    - Do you feel lonely?
    - Do you miss having company?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    reply:
      AFFIRMATIVE: I'm here with you. Shall we talk for a while?
      NEGATIVE: I'm glad. You have good people around you.
      NOTHING: Oh, you might not hear. Do you feel lonely?
      OTHERS:
      - text: I like spending time with you.
        gir: true
  QUESTION/PAIN:
    description: Whether the person is in pain.
    speech:
    - Does anything hurt?
    - Are you in pain anywhere?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    reply:
      AFFIRMATIVE: I'm sorry it hurts. Shall I call someone for you?
      NEGATIVE: I'm glad nothing hurts.
      NOTHING: Oh, you might not hear. Does anything hurt?
      OTHERS:
      - text: Please tell me if something hurts.
        gir: true
  QUESTION/LIKE/MUSIC:
    description: A preference question; DISLIKE is NEGATIVE.
    speech:
    - Do you like music?
    - Shall we listen to some music?
    condition:
    - AFFIRMATIVE
    - NEGATIVE
    - NOTHING
    - OTHERS
    reply:
      AFFIRMATIVE: Music makes me happy too. Shall I sing for you?
      NEGATIVE: All right, we can enjoy the quiet.
      NOTHING: Oh, you might not hear. Do you like music?
      OTHERS:
      - text: Let's listen to music some time.
        gir: true
