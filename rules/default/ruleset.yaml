kind: rule-set
version: 1
name: default
description: >
  The bundled knowledge of empathy_rules: the concepts, conditional questions and PRIORITY
  tables of paper 000 (touch + dialogue robot), and the knowledge later kinds add.
