kind: concept-hierarchy
version: 1
description: Concepts the device layer adds to the core (gesture classes of the touch array).
concepts:
  TAP:
    is_a: [TOUCH]
    label: tap
    description: One short contact on one sensor.
